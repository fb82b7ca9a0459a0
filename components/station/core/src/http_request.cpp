#include "peral/station/http_request.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace peral::station {
namespace {

bool is_tchar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) ||
         std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}
std::string lower(std::string_view s) {
  std::string o(s);
  for (auto& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool percent_decode(std::string_view in, std::string& out, bool form) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      int h = hexval(in[i + 1]), l = hexval(in[i + 2]);
      if (h < 0 || l < 0) return false;
      c = static_cast<char>(h * 16 + l);
      i += 2;
    } else if (form && c == '+') {
      c = ' ';
    }
    if (c == '\0') return false;
    out.push_back(c);
  }
  return true;
}

bool parse_query(std::string_view q, std::map<std::string, std::string>& out) {
  while (!q.empty()) {
    auto amp = q.find('&');
    std::string_view part = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
    if (part.empty()) continue;
    auto eq = part.find('=');
    std::string k, v;
    if (!percent_decode(part.substr(0, eq), k, true)) return false;
    if (eq != std::string_view::npos && !percent_decode(part.substr(eq + 1), v, true)) return false;
    out[k] = v;
  }
  return true;
}

bool parse_bounded_double(const std::string& s, double lo, double hi, double& out) {
  if (s.empty() || s.size() > 32) return false;
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || v < lo || v > hi)
    return false;
  out = v;
  return true;
}

void HttpRequestParser::reset() {
  state_ = State::NeedMore;
  phase_ = Phase::RequestLine;
  line_.clear();
  header_bytes_ = body_left_ = consumed_ = total_ = 0;
  req_ = {};
  status_ = 0;
  reason_.clear();
}

HttpRequestParser::State HttpRequestParser::fail(int status, std::string reason) {
  state_ = State::Error;
  status_ = status;
  reason_ = std::move(reason);
  return state_;
}

bool HttpRequestParser::parse_request_line(std::string_view line) {
  auto sp1 = line.find(' ');
  auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos)
    return fail(400, "malformed request line"), false;
  auto method = line.substr(0, sp1), target = line.substr(sp1 + 1, sp2 - sp1 - 1),
       version = line.substr(sp2 + 1);
  if (method.empty() || method.size() > 16) return fail(400, "bad method"), false;
  for (char c : method)
    if (!is_tchar(c)) return fail(400, "bad method"), false;
  if (version != "HTTP/1.1" && version != "HTTP/1.0") {
    if (version.rfind("HTTP/", 0) == 0) return fail(505, "HTTP version not supported"), false;
    return fail(400, "bad HTTP version"), false;
  }
  if (target.empty() || target[0] != '/')
    return fail(400, "request target must be an absolute path"), false;
  for (char c : target)
    if (static_cast<unsigned char>(c) <= 0x20 || static_cast<unsigned char>(c) >= 0x7F)
      return fail(400, "bad byte in target"), false;
  auto qm = target.find('?');
  if (!percent_decode(target.substr(0, qm), req_.path, false))
    return fail(400, "bad percent-escape in path"), false;
  if (qm != std::string_view::npos && !parse_query(target.substr(qm + 1), req_.query))
    return fail(400, "bad query string"), false;
  if (req_.path.find("/../") != std::string::npos ||
      (req_.path.size() >= 3 && req_.path.compare(req_.path.size() - 3, 3, "/..") == 0))
    return fail(400, "dot-dot path"), false;
  req_.method = std::string(method);
  req_.keep_alive = version == "HTTP/1.1";
  return true;
}

bool HttpRequestParser::parse_header(std::string_view line) {
  if (req_.headers.size() >= limits_.max_headers) return fail(431, "too many headers"), false;
  auto colon = line.find(':');
  if (colon == std::string_view::npos || colon == 0)
    return fail(400, "malformed header line"), false;
  auto name = line.substr(0, colon);
  for (char c : name)
    if (!is_tchar(c)) return fail(400, "bad header name"), false;
  auto value = trim(line.substr(colon + 1));
  for (char c : value)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F)
      return fail(400, "control byte in header value"), false;
  auto key = lower(name);
  if (req_.headers.count(key) && (key == "content-length" || key == "host"))
    return fail(400, "duplicate " + key), false;
  req_.headers[key] = std::string(value);
  return true;
}

HttpRequestParser::State HttpRequestParser::headers_done() {
  if (req_.headers.count("transfer-encoding")) return fail(501, "transfer-encoding not supported");
  auto conn = req_.headers.find("connection");
  if (conn != req_.headers.end()) {
    auto v = lower(conn->second);
    if (v == "close") req_.keep_alive = false;
    if (v == "keep-alive") req_.keep_alive = true;
  }
  auto cl = req_.headers.find("content-length");
  if (cl != req_.headers.end()) {
    const auto& s = cl->second;
    if (s.empty() || s.size() > 12) return fail(400, "bad content-length");
    std::size_t n = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (ec != std::errc() || p != s.data() + s.size()) return fail(400, "bad content-length");
    if (n > limits_.max_body) return fail(413, "body too large");
    body_left_ = n;
  }
  if (body_left_ == 0) return state_ = State::Complete;
  phase_ = Phase::Body;
  return state_;
}

HttpRequestParser::State HttpRequestParser::feed(std::string_view bytes) {
  consumed_ = 0;  // of this input; total_ counts since reset()
  if (state_ != State::NeedMore) return state_;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    ++consumed_;
    ++total_;
    char c = bytes[i];
    if (phase_ == Phase::Body) {
      std::size_t take = std::min(body_left_, bytes.size() - i);
      req_.body.append(bytes.data() + i, take);
      body_left_ -= take;
      consumed_ += take - 1;
      total_ += take - 1;
      i += take - 1;
      if (body_left_ == 0) return state_ = State::Complete;
      continue;
    }
    if (c != '\n') {
      line_.push_back(c);
      if (phase_ == Phase::RequestLine && line_.size() > limits_.max_request_line)
        return fail(414, "request line too long");
      if (phase_ == Phase::Headers && header_bytes_ + line_.size() > limits_.max_header_bytes)
        return fail(431, "headers too large");
      continue;
    }
    std::string_view line(line_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find('\r') != std::string_view::npos || line.find('\0') != std::string_view::npos)
      return fail(400, "stray CR or NUL");
    if (phase_ == Phase::RequestLine) {
      if (line.empty() && req_.method.empty() &&
          total_ <= 4) {  // tolerate leading CRLFs (RFC 9112 2.2)
        line_.clear();
        continue;
      }
      if (!parse_request_line(line)) return state_;
      phase_ = Phase::Headers;
    } else if (line.empty()) {
      line_.clear();
      if (headers_done() != State::NeedMore) return state_;
      continue;
    } else {
      if (line[0] == ' ' || line[0] == '\t') return fail(400, "obsolete header folding");
      header_bytes_ += line_.size() + 1;
      if (!parse_header(line)) return state_;
    }
    line_.clear();
  }
  return state_;
}

namespace {
bool same(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}
}  // namespace

bool request_has_token(const HttpRequest& r, const std::string& token, bool* via_query) {
  if (via_query) *via_query = false;
  if (token.empty()) return true;
  if (auto q = r.query.find("token"); q != r.query.end() && same(q->second, token)) {
    if (via_query) *via_query = true;
    return true;
  }
  if (auto h = r.headers.find("authorization"); h != r.headers.end() &&
                                                h->second.rfind("Bearer ", 0) == 0 &&
                                                same(h->second.substr(7), token))
    return true;
  if (auto c = r.headers.find("cookie"); c != r.headers.end()) {
    std::string_view v = c->second;
    while (!v.empty()) {
      auto semi = v.find(';');
      std::string_view kv = v.substr(0, semi);
      while (!kv.empty() && kv.front() == ' ') kv.remove_prefix(1);
      if (kv.rfind("peral_token=", 0) == 0 && same(std::string(kv.substr(12)), token)) return true;
      if (semi == std::string_view::npos) break;
      v.remove_prefix(semi + 1);
    }
  }
  return false;
}

}  // namespace peral::station
