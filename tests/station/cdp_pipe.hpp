#pragma once
// Drives Debian's headless Chromium over the DevTools protocol on a pipe
// (--remote-debugging-pipe: commands in on fd 3, replies out on fd 4, NUL-terminated JSON), so a
// test can open a page, read its JavaScript state and take screenshots without any extra tool.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "peral/util/process.hpp"

namespace peral::testing {

inline std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

class Chromium {
 public:
  /// Starts `binary` headless with a fresh profile in `profile_dir`; its output goes to `log`.
  Chromium(const std::string& binary, const std::filesystem::path& profile_dir,
           const std::filesystem::path& log) {
    int in[2], out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) return;
    // The flags a root, offline, GPU-less machine needs (see the machine notes); the DevTools
    // pipe is fds 3 (commands in) and 4 (replies out).
    util::SpawnOptions o;
    o.args = {binary,
              "--headless",
              "--no-sandbox",
              "--disable-gpu",
              "--disable-quic",
              "--no-first-run",
              "--disable-background-networking",
              "--disable-component-update",
              "--disable-sync",
              "--disable-dev-shm-usage",
              "--window-size=1400,900",
              "--remote-debugging-pipe",
              "--user-data-dir=" + profile_dir.string(),
              "about:blank"};
    o.log = log.string();
    o.fds = {{in[0], 3}, {out[1], 4}};
    o.close_from = 5;
    pid_ = util::spawn_process(o);
    ::close(in[0]);
    ::close(out[1]);
    wr_ = in[1];
    rd_ = out[0];
  }
  ~Chromium() {
    if (wr_ >= 0) ::close(wr_);
    if (rd_ >= 0) ::close(rd_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      for (int i = 0; i < 100; ++i) {
        if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
        ::usleep(50000);
      }
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  bool ok() const { return pid_ > 0 && wr_ >= 0; }

  /// Send a command (to the page session once attached) and wait for its reply; the reply's
  /// "result", or a json with "error" on failure or timeout.
  nlohmann::json call(const std::string& method, nlohmann::json params = nlohmann::json::object(),
                      double timeout_s = 30, bool browser_level = false) {
    nlohmann::json msg = {{"id", ++id_}, {"method", method}, {"params", std::move(params)}};
    if (!session_.empty() && !browser_level) msg["sessionId"] = session_;
    std::string s = msg.dump();
    s.push_back('\0');
    for (std::size_t off = 0; off < s.size();) {
      ssize_t n = ::write(wr_, s.data() + off, s.size() - off);
      if (n <= 0) return {{"error", "write to chromium failed"}};
      off += static_cast<std::size_t>(n);
    }
    auto deadline = std::chrono::steady_clock::now() +
                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(timeout_s));
    for (;;) {
      auto reply = next(deadline);
      if (reply.contains("error") && !reply.contains("id")) return reply;
      if (reply.value("id", -1) == id_) return reply.contains("error") ? reply : reply["result"];
    }
  }

  /// Open `url` in a new tab and attach to it (later calls go to that page).
  bool open(const std::string& url) {
    auto t = call("Target.createTarget", {{"url", url}}, 30, true);
    if (!t.contains("targetId")) return false;
    auto a =
        call("Target.attachToTarget", {{"targetId", t["targetId"]}, {"flatten", true}}, 30, true);
    if (!a.contains("sessionId")) return false;
    session_ = a["sessionId"].get<std::string>();
    call("Page.enable");
    call("Runtime.enable");
    return true;
  }

  /// Value of a JavaScript expression (returnByValue), or null.
  nlohmann::json eval(const std::string& expr) {
    auto r = call("Runtime.evaluate", {{"expression", expr}, {"returnByValue", true}});
    if (!r.contains("result") || !r["result"].contains("value")) return nullptr;
    return r["result"]["value"];
  }

  /// PNG screenshot of the page to `file`; false on failure.
  bool screenshot(const std::filesystem::path& file) {
    auto r = call("Page.captureScreenshot", {{"format", "png"}}, 60);
    if (!r.contains("data")) return false;
    auto png = base64_decode(r["data"].get<std::string>());
    std::ofstream(file, std::ios::binary)
        .write(png.data(), static_cast<std::streamsize>(png.size()));
    return png.size() > 8 && png.compare(1, 3, "PNG") == 0;
  }

 private:
  nlohmann::json next(std::chrono::steady_clock::time_point deadline) {
    for (;;) {
      auto nul = buf_.find('\0');
      if (nul != std::string::npos) {
        auto j = nlohmann::json::parse(buf_.substr(0, nul), nullptr, false);
        buf_.erase(0, nul + 1);
        if (!j.is_discarded()) return j;
        continue;
      }
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                      deadline - std::chrono::steady_clock::now())
                      .count();
      if (left <= 0) return {{"error", "timeout waiting for chromium"}};
      pollfd p{rd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char tmp[65536];
      ssize_t n = ::read(rd_, tmp, sizeof tmp);
      if (n <= 0) return {{"error", "chromium closed the pipe"}};
      buf_.append(tmp, static_cast<std::size_t>(n));
    }
  }
  static std::string base64_decode(const std::string& in) {
    std::string out;
    int val = 0, bits = -8;
    for (unsigned char c : in) {
      int d = c >= 'A' && c <= 'Z'   ? c - 'A'
              : c >= 'a' && c <= 'z' ? c - 'a' + 26
              : c >= '0' && c <= '9' ? c - '0' + 52
              : c == '+'             ? 62
              : c == '/'             ? 63
                                     : -1;
      if (d < 0) continue;
      val = (val << 6) + d;
      bits += 6;
      if (bits >= 0) {
        out.push_back(static_cast<char>((val >> bits) & 0xFF));
        bits -= 8;
      }
    }
    return out;
  }

  pid_t pid_{-1};
  int wr_{-1}, rd_{-1};
  int id_{0};
  std::string session_, buf_;
};

}  // namespace peral::testing
