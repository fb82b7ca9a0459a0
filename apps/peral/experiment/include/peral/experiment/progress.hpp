#pragma once
// Progress on stderr: a redrawn bar with ETA on a terminal, plain lines otherwise.
#include <chrono>
#include <cstdio>
#include <string>

namespace peral::experiment {

class Progress {
 public:
  /// `total_work`: sum of the runs' simulated seconds (the ETA weights runs by duration).
  Progress(std::size_t runs, double total_work, bool bar, std::FILE* out = stderr);
  void finished(const std::string& id, const std::string& status, double wall_s, double work,
                double rtf);
  void tick(std::size_t running);  ///< redraw the bar (no-op without a bar)
  void done();
  static std::string format_duration(double s);

 private:
  double elapsed() const;
  std::string eta() const;
  std::size_t runs_, done_{0}, failed_{0};
  double total_, work_done_{0.0};
  bool bar_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace peral::experiment
