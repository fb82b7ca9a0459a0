// The station's HTTP request parser is total: valid requests parse (also split at every byte),
// each kind of bad input gets its status, and random or mutated bytes never crash it or make it
// buffer beyond its limits. The server answers a real socket and drops a client that stops reading.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include "peral/station/http_request.hpp"
#include "peral/station/http_server.hpp"

using namespace peral::station;
using State = HttpRequestParser::State;

namespace {
int status_of(const std::string& s) {
  HttpRequestParser p;
  auto st = p.feed(s);
  return st == State::Error ? p.error_status() : st == State::Complete ? 200 : 0;
}
}  // namespace

TEST(HttpRequest, ParsesAValidRequestSplitAtEveryByte) {
  const std::string req =
      "POST /api/teleop?v=0.25&w=-1.5&name=a%20b HTTP/1.1\r\nHost: x\r\nContent-Length: 7\r\nX-A:  "
      "1 \r\n\r\nv=1&w=2";
  for (std::size_t cut = 0; cut <= req.size(); ++cut) {
    HttpRequestParser p;
    auto a = p.feed(std::string_view(req).substr(0, cut));
    auto b = a == State::Complete ? a : p.feed(std::string_view(req).substr(cut));
    ASSERT_EQ(b, State::Complete) << cut << " " << p.error_reason();
    EXPECT_EQ(p.request().method, "POST");
    EXPECT_EQ(p.request().path, "/api/teleop");
    EXPECT_EQ(p.request().query.at("v"), "0.25");
    EXPECT_EQ(p.request().query.at("name"), "a b");
    EXPECT_EQ(p.request().headers.at("x-a"), "1");
    EXPECT_EQ(p.request().body, "v=1&w=2");
  }
}

TEST(HttpRequest, PipelinedRequestsReportWhatTheyConsumed) {
  std::string two = "GET /a HTTP/1.1\r\n\r\nGET /b HTTP/1.1\r\n\r\n";
  HttpRequestParser p;
  ASSERT_EQ(p.feed(two), State::Complete);
  EXPECT_EQ(p.request().path, "/a");
  auto rest = two.substr(p.consumed());
  p.reset();
  ASSERT_EQ(p.feed(rest), State::Complete);
  EXPECT_EQ(p.request().path, "/b");
}

// Issue 13 (fuzz_http): consumed() counted since reset(), so when a request spanned two reads the
// server skipped that many bytes of the read that completed it, and the pipelined request after
// it was lost (or became a 400).
TEST(HttpRequest, RequestSpanningTwoReadsKeepsThePipelinedNext) {
  const std::string first = "GET /a HTTP/1.1\r\n", second = "\r\nGET /b HTTP/1.1\r\n\r\n";
  HttpRequestParser p;
  ASSERT_EQ(p.feed(first), State::NeedMore);
  EXPECT_EQ(p.consumed(), first.size());
  ASSERT_EQ(p.feed(second), State::Complete);
  EXPECT_EQ(p.request().path, "/a");
  EXPECT_EQ(p.consumed(), 2u);  // of this input: the CRLF that ended the headers
  auto rest = second.substr(p.consumed());
  p.reset();
  ASSERT_EQ(p.feed(rest), State::Complete);
  EXPECT_EQ(p.request().path, "/b");
}

TEST(HttpRequest, EachBadInputGetsItsStatus) {
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\n\r\n"), 200);
  EXPECT_EQ(status_of("GET /\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/2.0\r\n\r\n"), 505);
  EXPECT_EQ(status_of("GET http://x/ HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("G(T / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET /%zz HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET /%00 HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET /a/../b HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nBad Header\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nA: b\r\n folded\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nA: b\x01\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nContent-Length: 5\r\nContent-Length: 5\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nContent-Length: -1\r\n\r\n"), 400);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nContent-Length: 99999999999999\r\n\r\n"), 400);
  EXPECT_EQ(status_of("POST / HTTP/1.1\r\nContent-Length: 5000\r\n\r\n"), 413);
  EXPECT_EQ(status_of("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), 501);
  EXPECT_EQ(status_of("GET /" + std::string(3000, 'a') + " HTTP/1.1\r\n\r\n"), 414);
  EXPECT_EQ(status_of("GET / HTTP/1.1\r\nA: " + std::string(9000, 'a') + "\r\n\r\n"), 431);
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 60; ++i) {
    many += "H";
    many += std::to_string(i);
    many += ": x\r\n";
  }
  EXPECT_EQ(status_of(many + "\r\n"), 431);
  EXPECT_EQ(status_of("GET / HTTP/1.1\rX\n\r\n"), 400);
}

TEST(HttpRequest, RandomAndMutatedBytesNeverCrash) {
  std::mt19937 rng(7);
  const std::string seed =
      "POST /api/teleop?v=1&w=2 HTTP/1.1\r\nHost: a\r\nContent-Length: 3\r\n\r\nabc";
  int complete = 0, errors = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string s;
    if (i % 2) {
      s.resize(rng() % 200);
      for (auto& c : s) c = static_cast<char>(rng());
    } else {
      s = seed;
      for (int k = 0; k < 3; ++k) s[rng() % s.size()] = static_cast<char>(rng());
    }
    HttpRequestParser p;
    std::size_t at = 0;
    State st = State::NeedMore;
    while (at < s.size() && st == State::NeedMore) {  // in random pieces
      std::size_t n = 1 + rng() % 16;
      st = p.feed(std::string_view(s).substr(at, n));
      at += n;
    }
    complete += st == State::Complete;
    errors += st == State::Error;
    if (st == State::Error) {
      EXPECT_GE(p.error_status(), 400);
      EXPECT_FALSE(p.error_reason().empty());
    }
  }
  EXPECT_GT(complete, 0);
  EXPECT_GT(errors, 0);
}

TEST(HttpRequest, NumbersAreBoundedAndWhole) {
  double v = 0;
  EXPECT_TRUE(parse_bounded_double("0.25", -1, 1, v));
  EXPECT_DOUBLE_EQ(v, 0.25);
  EXPECT_FALSE(parse_bounded_double("2", -1, 1, v));
  EXPECT_FALSE(parse_bounded_double("nan", -1, 1, v));
  EXPECT_FALSE(parse_bounded_double("inf", -1e308, 1e308, v));
  EXPECT_FALSE(parse_bounded_double("0.1x", -1, 1, v));
  EXPECT_FALSE(parse_bounded_double("", -1, 1, v));
  EXPECT_FALSE(parse_bounded_double(std::string(100, '1'), -1e308, 1e308, v));
}

namespace {
int connect_to(int port) {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}
std::string exchange(int port, const std::string& req) {
  int fd = connect_to(port);
  if (fd < 0) return "";
  ::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}
}  // namespace

TEST(HttpServer, AnswersRequestsErrorsAndEvents) {
  HttpServer s;
  HttpServerOptions o;
  o.port = 0;
  o.max_output = 64 * 1024;
  std::string err;
  ASSERT_TRUE(s.start(
      o,
      [](const HttpRequest& r) {
        return HttpResponse{200, "text/plain", "hi " + r.path, {}};
      },
      &err))
      << err;
  auto ok = exchange(s.port(), "GET /x HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(ok.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << ok;
  EXPECT_NE(ok.find("\r\n\r\nhi /x"), std::string::npos);
  auto bad = exchange(s.port(), "GARBAGE\r\n\r\n");
  EXPECT_EQ(bad.rfind("HTTP/1.1 400", 0), 0u) << bad;

  // An event-stream client gets retained events, then live ones.
  s.broadcast("map", "{\"v\":1}", true);
  int fd = connect_to(s.port());
  ASSERT_GE(fd, 0);
  std::string req = "GET /api/events HTTP/1.1\r\n\r\n";
  ::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
  std::string got;
  char buf[4096];
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool sent_live = false;
  while (got.find("event: state\ndata: live") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
    if (!sent_live && got.find("event: map\ndata: {\"v\":1}\n\n") != std::string::npos) {
      s.broadcast("state", "live", false);
      sent_live = true;
    }
  }
  EXPECT_NE(got.find("text/event-stream"), std::string::npos) << got;
  EXPECT_NE(got.find("event: state\ndata: live\n\n"), std::string::npos) << got;

  // A client that stops reading is dropped, and broadcasting never blocks.
  auto t0 = std::chrono::steady_clock::now();
  std::string big(16 * 1024, 'x');
  while (s.stats().dropped_slow == 0 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    s.broadcast("state", big, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_GE(s.stats().dropped_slow, 1u);
  ::close(fd);
  s.stop();
}
