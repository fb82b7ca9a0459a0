#include "peral/experiment/progress.hpp"

#include <algorithm>
#include <cmath>

namespace peral::experiment {

Progress::Progress(std::size_t runs, double total_work, bool bar, std::FILE* out)
    : runs_(runs),
      total_(total_work),
      bar_(bar),
      out_(out),
      t0_(std::chrono::steady_clock::now()) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%lds", t);
  return b;
}

std::string Progress::eta() const {
  // Weighted by simulated seconds: runs of different durations count proportionally.
  if (work_done_ <= 0.0) return "?";
  return format_duration(elapsed() * (total_ - work_done_) / work_done_);
}

void Progress::finished(const std::string& id, const std::string& status, double wall_s,
                        double work, double rtf) {
  ++done_;
  if (status != "ok") ++failed_;
  work_done_ += work;
  if (bar_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "[%zu/%zu] %-44s %-11s %6.1f s wall  rtf %5.2f  ETA %s\n", done_, runs_,
               id.c_str(), status.c_str(), wall_s, rtf, eta().c_str());
  std::fflush(out_);
}

void Progress::tick(std::size_t running) {
  if (!bar_) return;
  const int width = 30;
  const double frac = total_ > 0 ? std::clamp(work_done_ / total_, 0.0, 1.0) : 0.0;
  const int fill = static_cast<int>(frac * width);
  std::string b(static_cast<std::size_t>(fill), '#');
  b += std::string(static_cast<std::size_t>(width - fill), '.');
  std::fprintf(out_,
               "\r\033[K[%s] %3.0f%%  %zu/%zu done, %zu running, %zu failed  elapsed %s  ETA %s",
               b.c_str(), frac * 100, done_, runs_, running, failed_,
               format_duration(elapsed()).c_str(), eta().c_str());
  std::fflush(out_);
}

void Progress::done() {
  if (bar_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%zu runs in %s, %zu failed\n", done_, format_duration(elapsed()).c_str(),
               failed_);
  std::fflush(out_);
}

}  // namespace peral::experiment
