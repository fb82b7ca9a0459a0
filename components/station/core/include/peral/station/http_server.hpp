#pragma once
// A small poll()-based HTTP/1.1 server on one thread: static pages and JSON from a handler, and
// one server-sent-events stream that the owner feeds with broadcast(). Never blocks the caller:
// broadcast() only appends to per-client buffers, and a client whose buffer exceeds
// `max_output` (a browser that stopped reading) is disconnected instead of growing it.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "peral/station/http_request.hpp"

namespace peral::station {

struct HttpResponse {
  int status{200};
  std::string content_type{"text/plain; charset=utf-8"};
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

struct HttpServerOptions {
  std::string bind{"127.0.0.1"};  ///< IPv4 address to listen on (0.0.0.0: every interface)
  int port{8080};                 ///< 0: any free port (see HttpServer::port())
  std::size_t max_clients{32};
  std::size_t max_output{4u << 20};  ///< [B] per-client unsent bytes before it is dropped
  double idle_timeout{60.0};         ///< [s] a connection without a complete request is closed
  std::string events_path{"/api/events"};
  /// When set (DDS Security on), every request must carry it: `?token=` (the link the station
  /// prints; answered with a cookie), the cookie `peral_token`, or `Authorization: Bearer`. Else
  /// 401.
  std::string token;
  HttpLimits limits;
};

struct HttpServerStats {
  std::uint64_t requests{0}, bad_requests{0}, dropped_slow{0}, events_sent{0};
  std::size_t clients{0}, stream_clients{0};
};

class HttpServer {
 public:
  using Handler = std::function<HttpResponse(const HttpRequest&)>;

  HttpServer();
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  bool start(const HttpServerOptions& opt, Handler handler, std::string* error);
  void stop();
  int port() const { return port_; }
  /// Queue `data` as event `event` to every stream client; `retain` also keeps it as what new
  /// stream clients receive first (the latest of each retained event name).
  void broadcast(const std::string& event, const std::string& data, bool retain = false);
  HttpServerStats stats() const;

  /// The SSE wire form of one event (each data line prefixed "data: ").
  static std::string sse_frame(const std::string& event, const std::string& data);
  static std::string format_response(const HttpResponse& r, bool keep_alive);

 private:
  struct Client;
  void loop();
  void on_readable(Client& c);
  void wake();

  HttpServerOptions opt_;
  Handler handler_;
  int listen_fd_{-1}, wake_rd_{-1}, wake_wr_{-1}, port_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
  mutable std::mutex mu_;  // clients_' output buffers, retained_, stats_
  std::map<int, std::unique_ptr<Client>> clients_;
  std::map<std::string, std::string> retained_;
  HttpServerStats stats_;
};

}  // namespace peral::station
