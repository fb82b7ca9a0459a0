#pragma once
// Incremental HTTP/1.x request parser for the station's web server. Total: any byte sequence
// ends in Complete or in an error with the status to answer (400, 413, 414, 431, 501, 505),
// never in a crash, an unbounded buffer or a read past the input. Limits are small on purpose:
// the server only serves a page, an event stream and tiny teleop commands.
#include <cstddef>
#include <map>
#include <string>
#include <string_view>

namespace peral::station {

struct HttpLimits {
  std::size_t max_request_line{2048};  ///< [B] 414 beyond
  std::size_t max_header_bytes{8192};  ///< [B] all header lines together; 431 beyond
  std::size_t max_headers{48};         ///< 431 beyond
  std::size_t max_body{4096};          ///< [B] 413 beyond
};

struct HttpRequest {
  std::string method;                          ///< GET, POST, ...
  std::string path;                            ///< percent-decoded, starts with '/'
  std::map<std::string, std::string> query;    ///< percent-decoded
  std::map<std::string, std::string> headers;  ///< names lower-cased
  std::string body;
  bool keep_alive{true};
};

class HttpRequestParser {
 public:
  enum class State { NeedMore, Complete, Error };

  explicit HttpRequestParser(HttpLimits limits = {}) : limits_(limits) {}
  /// Feed bytes; returns the state. `consumed()`: how many bytes of this call's input were taken
  /// (all of them for NeedMore); after Complete the rest is the next request: call reset(), then
  /// feed the rest. (It counted since reset() before: a request that spanned two reads made the
  /// server drop that many bytes of the next pipelined request.)
  State feed(std::string_view bytes);
  State state() const { return state_; }
  const HttpRequest& request() const { return req_; }
  int error_status() const { return status_; }  ///< for Error
  const std::string& error_reason() const { return reason_; }
  std::size_t consumed() const { return consumed_; }
  void reset();

 private:
  State fail(int status, std::string reason);
  bool parse_request_line(std::string_view line);
  bool parse_header(std::string_view line);
  State headers_done();

  HttpLimits limits_;
  State state_{State::NeedMore};
  enum class Phase { RequestLine, Headers, Body } phase_{Phase::RequestLine};
  std::string line_;  // current partial line
  std::size_t header_bytes_{0}, body_left_{0}, consumed_{0}, total_{0};
  HttpRequest req_;
  int status_{0};
  std::string reason_;
};

/// Strict percent-decoding ('+' as space when `form`); false on a bad escape or a NUL byte.
bool percent_decode(std::string_view in, std::string& out, bool form);
/// key=value&... (form-urlencoded); false on a bad escape.
bool parse_query(std::string_view q, std::map<std::string, std::string>& out);
/// Whether `r` carries `token` (query `token`, cookie `peral_token` or `Authorization: Bearer`),
/// compared in constant time; `via_query` tells the caller to hand out the cookie.
bool request_has_token(const HttpRequest& r, const std::string& token, bool* via_query = nullptr);

/// A finite number in [lo, hi] parsed from the whole string, else false.
bool parse_bounded_double(const std::string& s, double lo, double hi, double& out);

}  // namespace peral::station
