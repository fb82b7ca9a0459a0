#include "peral/station/http_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace peral::station {

namespace {
using Clock = std::chrono::steady_clock;

const char* reason_phrase(int s) {
  switch (s) {
    case 200:
      return "OK";
    case 204:
      return "No Content";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 431:
      return "Request Header Fields Too Large";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 505:
      return "HTTP Version Not Supported";
    default:
      return "Error";
  }
}
void set_nonblocking(int fd) {
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
}
}  // namespace

struct HttpServer::Client {
  int fd{-1};
  HttpRequestParser parser;
  std::string out;     // unsent bytes
  bool stream{false};  // an event-stream client
  bool close_after{false};
  Clock::time_point last_activity{Clock::now()};
  explicit Client(int f, const HttpLimits& l) : fd(f), parser(l) {}
};

HttpServer::HttpServer() = default;
HttpServer::~HttpServer() {
  stop();
}

std::string HttpServer::sse_frame(const std::string& event, const std::string& data) {
  std::string f = "event: " + event + "\n";
  std::size_t start = 0;
  while (start <= data.size()) {
    auto nl = data.find('\n', start);
    f += "data: " + data.substr(start, nl == std::string::npos ? std::string::npos : nl - start) +
         "\n";
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return f + "\n";
}

std::string HttpServer::format_response(const HttpResponse& r, bool keep_alive) {
  std::string s = "HTTP/1.1 " + std::to_string(r.status) + " " + reason_phrase(r.status) + "\r\n";
  s += "Content-Type: " + r.content_type + "\r\nContent-Length: " + std::to_string(r.body.size()) +
       "\r\n";
  s += "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n";
  for (auto& [k, v] : r.headers) s += k + ": " + v + "\r\n";
  s += keep_alive ? "Connection: keep-alive\r\n\r\n" : "Connection: close\r\n\r\n";
  return s + r.body;
}

bool HttpServer::start(const HttpServerOptions& opt, Handler handler, std::string* error) {
  opt_ = opt;
  handler_ = std::move(handler);
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(opt.port));
  if (::inet_pton(AF_INET, opt.bind.c_str(), &a.sin_addr) != 1) {
    if (error) *error = "bad bind address '" + opt.bind + "' (an IPv4 address)";
    ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    if (error)
      *error = "cannot listen on " + opt.bind + ":" + std::to_string(opt.port) + ": " +
               std::strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  socklen_t len = sizeof a;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  set_nonblocking(listen_fd_);
  int p[2];
  if (::pipe2(p, O_NONBLOCK | O_CLOEXEC) != 0) {
    if (error) *error = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  wake_rd_ = p[0];
  wake_wr_ = p[1];
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  return true;
}

void HttpServer::stop() {
  if (!running_.exchange(false)) return;
  wake();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lk(mu_);
  for (auto& [fd, c] : clients_) ::close(fd);
  clients_.clear();
  ::close(listen_fd_);
  ::close(wake_rd_);
  ::close(wake_wr_);
  listen_fd_ = wake_rd_ = wake_wr_ = -1;
}

void HttpServer::wake() {
  if (wake_wr_ >= 0) {
    char b = 1;
    [[maybe_unused]] auto n = ::write(wake_wr_, &b, 1);
  }
}

void HttpServer::broadcast(const std::string& event, const std::string& data, bool retain) {
  std::string frame = sse_frame(event, data);
  {
    std::lock_guard lk(mu_);
    if (retain) retained_[event] = frame;
    for (auto& [fd, c] : clients_) {
      if (!c->stream) continue;
      if (c->out.size() + frame.size() > opt_.max_output) {
        c->close_after = true;  // stopped reading: drop it rather than buffer without bound
        c->out.clear();
        ++stats_.dropped_slow;
        continue;
      }
      c->out += frame;
      ++stats_.events_sent;
    }
  }
  wake();
}

HttpServerStats HttpServer::stats() const {
  std::lock_guard lk(mu_);
  auto s = stats_;
  s.clients = clients_.size();
  s.stream_clients = 0;
  for (auto& [fd, c] : clients_) s.stream_clients += c->stream ? 1 : 0;
  return s;
}

// Read what is there, answer each complete request; errors answer their status and close.
void HttpServer::on_readable(Client& c) {
  char buf[4096];
  for (;;) {
    ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      std::lock_guard lk(mu_);
      c.close_after = true;
      c.out.clear();
      return;
    }
    if (n < 0) return;
    c.last_activity = Clock::now();
    if (c.stream) continue;  // an event-stream client has nothing more to say
    std::string_view in(buf, static_cast<std::size_t>(n));
    while (!in.empty() && !c.close_after) {
      auto st = c.parser.feed(in);
      if (st == HttpRequestParser::State::NeedMore) break;
      if (st == HttpRequestParser::State::Error) {
        HttpResponse r{c.parser.error_status(),
                       "text/plain; charset=utf-8",
                       c.parser.error_reason() + "\n",
                       {}};
        std::lock_guard lk(mu_);
        ++stats_.bad_requests;
        c.out += format_response(r, false);
        c.close_after = true;
        return;
      }
      in.remove_prefix(std::min(in.size(), c.parser.consumed()));
      const HttpRequest& req = c.parser.request();
      std::lock_guard lk(mu_);
      ++stats_.requests;
      bool token_in_query = false;
      if (!request_has_token(req, opt_.token, &token_in_query)) {
        HttpResponse r{401,
                       "text/plain; charset=utf-8",
                       "this station needs its access link (printed when it started)\n",
                       {}};
        c.out += format_response(r, false);
        c.close_after = true;
        return;
      }
      if (req.path == opt_.events_path && req.method == "GET") {
        c.stream = true;
        c.out +=
            "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
            "Connection: keep-alive\r\n\r\nretry: 1000\n\n";
        for (auto& [ev, frame] : retained_) c.out += frame;
        return;
      }
      HttpResponse r;
      try {
        mu_.unlock();
        r = handler_(req);
        mu_.lock();
      } catch (...) {
        mu_.lock();
        r = {500, "text/plain; charset=utf-8", "internal error\n", {}};
      }
      if (token_in_query)
        r.headers.emplace_back("Set-Cookie",
                               "peral_token=" + opt_.token + "; Path=/; HttpOnly; SameSite=Strict");
      c.out += format_response(r, req.keep_alive);
      if (!req.keep_alive) c.close_after = true;
      c.parser.reset();
    }
  }
}

void HttpServer::loop() {
  std::vector<pollfd> fds;
  while (running_) {
    fds.clear();
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({wake_rd_, POLLIN, 0});
    {
      std::lock_guard lk(mu_);
      for (auto& [fd, c] : clients_)
        fds.push_back({fd, static_cast<short>(POLLIN | (c->out.empty() ? 0 : POLLOUT)), 0});
    }
    int n = ::poll(fds.data(), fds.size(), 500);
    if (n < 0 && errno != EINTR) break;
    if (fds[1].revents & POLLIN) {
      char b[64];
      while (::read(wake_rd_, b, sizeof b) > 0) {}
    }
    if (fds[0].revents & POLLIN) {
      for (;;) {
        int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        std::lock_guard lk(mu_);
        if (clients_.size() >= opt_.max_clients) {
          static const std::string busy =
              format_response({503, "text/plain; charset=utf-8", "too many clients\n", {}}, false);
          [[maybe_unused]] auto w = ::send(fd, busy.data(), busy.size(), MSG_NOSIGNAL);
          ::close(fd);
          continue;
        }
        int one = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        clients_[fd] = std::make_unique<Client>(fd, opt_.limits);
      }
    }
    auto now = Clock::now();
    for (std::size_t i = 2; i < fds.size(); ++i) {
      Client* c;
      {
        std::lock_guard lk(mu_);
        auto it = clients_.find(fds[i].fd);
        if (it == clients_.end()) continue;
        c = it->second.get();
      }
      if (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) {
        std::lock_guard lk(mu_);
        c->close_after = true;
        c->out.clear();
      } else if (fds[i].revents & POLLIN) {
        on_readable(*c);
      }
      std::lock_guard lk(mu_);
      if (!c->out.empty() && (fds[i].revents & POLLOUT || c->close_after)) {
        ssize_t w = ::send(c->fd, c->out.data(), c->out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (w > 0)
          c->out.erase(0, static_cast<std::size_t>(w));
        else if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
          c->out.clear(), c->close_after = true;
      }
      bool idle = !c->stream &&
                  std::chrono::duration<double>(now - c->last_activity).count() > opt_.idle_timeout;
      if ((c->close_after && c->out.empty()) || idle) {
        ::close(c->fd);
        clients_.erase(c->fd);
      }
    }
  }
}

}  // namespace peral::station
