// libFuzzer: bytes a browser (or anyone on the station's port) sends to the station's web server:
// pipelined HTTP/1.x requests, fed in chunks whose size the input chooses, then what the station
// does with a complete request (token check, teleop form body, bounded numbers). Besides ASan /
// UBSan, checks the parser's contract: however the stream is chunked it reaches the same
// requests and the same error; an error carries an HTTP status; limits are never exceeded.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "peral/station/http_request.hpp"

using peral::station::HttpLimits;
using peral::station::HttpRequestParser;

namespace {

struct Outcome {
  std::vector<std::string> requests;  // method, path, body of each complete request
  int error{0};
  bool operator==(const Outcome&) const = default;
};

// What the station does with a request (station_component.cpp): token, teleop form, numbers.
void serve(const peral::station::HttpRequest& r) {
  bool via_query = false;
  (void)peral::station::request_has_token(r, "secret-token", &via_query);
  std::map<std::string, std::string> q = r.query;
  if (!r.body.empty() && !peral::station::parse_query(r.body, q)) return;
  double v = 0, w = 0;
  if (peral::station::parse_bounded_double(q["v"], -1.0, 1.0, v) &&
      (!std::isfinite(v) || v < -1 || v > 1))
    std::abort();
  if (peral::station::parse_bounded_double(q["w"], -2.0, 2.0, w) &&
      (!std::isfinite(w) || w < -2 || w > 2))
    std::abort();
}

Outcome parse(std::string_view in, std::size_t chunk, const HttpLimits& lim) {
  Outcome o;
  HttpRequestParser p(lim);
  for (std::size_t at = 0; at < in.size(); at += chunk) {
    std::string_view c = in.substr(at, std::min(chunk, in.size() - at));
    while (!c.empty()) {
      const auto s = p.feed(c);
      if (s == HttpRequestParser::State::Error) {
        if (p.error_status() < 400 || p.error_status() > 599 || p.error_reason().empty())
          std::abort();
        o.error = p.error_status();
        return o;
      }
      if (s == HttpRequestParser::State::NeedMore) {
        if (p.consumed() != c.size()) std::abort();  // all of it is in the parser's state
        break;
      }
      const auto& r = p.request();
      if (p.consumed() == 0 || p.consumed() > c.size() || r.path.empty() || r.path[0] != '/' ||
          r.body.size() > lim.max_body || r.headers.size() > lim.max_headers)
        std::abort();
      serve(r);
      o.requests.push_back(r.method + ' ' + r.path + ' ' + r.body);
      c.remove_prefix(p.consumed());  // the rest is the next request
      p.reset();
    }
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const std::string_view in(reinterpret_cast<const char*>(data + 1), size - 1);
  HttpLimits lim;
  lim.max_request_line = 256;
  lim.max_header_bytes = 1024;
  lim.max_headers = 8;
  lim.max_body = 512;
  const Outcome whole = parse(in, in.size() + 1, lim), parts = parse(in, chunk, lim);
  if (!(whole == parts)) std::abort();
  return 0;
}
