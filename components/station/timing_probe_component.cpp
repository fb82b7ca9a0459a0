// timing_probe: measures, inside the robot's process, what a station must never degrade: the
// wall-clock period of the control loop (drive/wheels) and the frame latency from a raw LiDAR
// frame to its registered cloud (lidar/raw -> cloud/registered, matched by stamp). On
// stop it logs and writes p50 / p99 / max to `out` (one `key value` line each). With `split_at`
// the same numbers come twice, for [warmup, split_at) (`*_before`) and after (`*_after`), so one
// run compares e.g. a live station with the same station killed at that moment.
#include <algorithm>
#include <chrono>
#include <map>
#include <sstream>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/util/atomic_file.hpp"

namespace peral::station {

class TimingProbeComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("out", out_, "Write the timing summary here on stop (empty: log only)");
    ctx.param("warmup", warmup_, "Ignore the first seconds (discovery, start-up)", "s");
    ctx.param("split_at", split_at_,
              "Also report before / after this many seconds from start (0: no split)", "s");
    ctx.subscribe<peral::msg::WheelCommand>(
        "drive/wheels",
        [this](const std::shared_ptr<const peral::msg::WheelCommand>&) {
          double t = wall();
          if (last_wheels_ > 0 && t > warmup_) periods_.push_back({t, t - last_wheels_});
          last_wheels_ = t;
        },
        Qos::state(100));
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        "lidar/raw",
        [this](const std::shared_ptr<const sensor_msgs::msg::PointCloud2>& m) {
          raw_at_[from_msg(m->header().stamp()).ns] = wall();
          if (raw_at_.size() > 100) raw_at_.erase(raw_at_.begin());
        },
        Qos::sensor(5));
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        "cloud/registered",
        [this](const std::shared_ptr<const sensor_msgs::msg::PointCloud2>& m) {
          // Odometry stamps the registered cloud at its frame's end: the raw frame is the last
          // one that started before it, at most two frame periods earlier.
          const auto ns = from_msg(m->header().stamp()).ns;
          auto it = raw_at_.upper_bound(ns);
          if (it == raw_at_.begin()) return;
          --it;
          if (ns - it->first > 200'000'000) return;
          const double t = wall();
          if (t > warmup_) latency_.push_back({t, t - it->second});
          raw_at_.erase(raw_at_.begin(), std::next(it));
        },
        Qos::sensor(5));
  }
  void start() override {
    t0_ = std::chrono::steady_clock::now();
    // A script that kills a station at split_at waits for this line
    // (tests/station/bench_station.py).
    ctx_->log().info("timing probe started (warmup {} s, split at {} s)", warmup_, split_at_);
  }
  void stop() override {
    std::map<std::string, double> s;
    summarise(0, 1e300, "", s);
    ctx_->log().info(
        "control loop period p50 {:.2f} / p99 {:.2f} / max {:.2f} ms ({} samples); frame latency "
        "p50 {:.1f} / p99 {:.1f} / max {:.1f} ms ({} frames)",
        s["loop_period_p50_ms"], s["loop_period_p99_ms"], s["loop_period_max_ms"], periods_.size(),
        s["frame_latency_p50_ms"], s["frame_latency_p99_ms"], s["frame_latency_max_ms"],
        latency_.size());
    if (split_at_ > 0) {
      summarise(0, split_at_, "_before", s);
      summarise(split_at_, 1e300, "_after", s);
    }
    if (out_.empty()) return;
    std::ostringstream text;
    for (auto& [k, v] : s) text << k << " " << v << "\n";
    if (std::string why; !util::write_file_atomic(out_, text.str(), &why))
      ctx_->log().error("timing probe: {}", why);
  }

 private:
  // p50 / p99 / max of the samples taken in [from, to), keys with `suffix`.
  void summarise(double from, double to, const std::string& suffix,
                 std::map<std::string, double>& s) const {
    auto put = [&](const std::vector<Sample>& all, const std::string& name, const char* count) {
      std::vector<double> v;
      for (const auto& x : all)
        if (x.at >= from && x.at < to) v.push_back(x.value);
      std::sort(v.begin(), v.end());
      auto q = [&](double p) {
        if (v.empty()) return 0.0;
        return 1e3 * v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size())))];
      };
      s[std::string(count) + suffix] = double(v.size());
      s[name + "_p50_ms" + suffix] = q(0.5);
      s[name + "_p99_ms" + suffix] = q(0.99);
      s[name + "_max_ms" + suffix] = q(1.0);
    };
    put(periods_, "loop_period", "loop_samples");
    put(latency_, "frame_latency", "frame_samples");
  }
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  Context* ctx_{nullptr};
  std::string out_;
  double warmup_{2.0};    ///< [s]
  double split_at_{0.0};  ///< [s] 0 = no before/after split
  struct Sample {
    double at;     ///< [s] since start
    double value;  ///< [s]
  };
  std::chrono::steady_clock::time_point t0_{std::chrono::steady_clock::now()};
  double last_wheels_{-1};
  std::map<std::int64_t, double> raw_at_;
  std::vector<Sample> periods_, latency_;
};

}  // namespace peral::station

PERAL_REGISTER_COMPONENT(
    peral::station::TimingProbeComponent, "timing_probe",
    "Measures control-loop period and LiDAR frame latency (wall clock) inside a robot process")
