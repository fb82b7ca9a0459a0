// lidar_ingest: raw LiDAR frames (lidar/raw) -> cleaned, time-sorted frames (lidar/points).
// With a rotating mount (mount_axis != 0) the points are first de-rotated into the fixed mount
// frame (encoder model, MountDerotator), so self filters and the output are in that frame.
#include <cmath>
#include <map>

#include "peral/component.hpp"
#include "peral/lidar_ingest/cloud_filter.hpp"
#include "peral/lidar_ingest/mount_derotator.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

namespace peral::lidar_ingest {

class LidarIngestComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    auto& c = cfg_;
    ctx.param("input", input_, "Raw cloud topic");
    ctx.param("output", output_, "Cleaned cloud topic");
    ctx.param("blind", c.blind, "Blind zone: points closer to the sensor are dropped", "m",
              Range::closed(0, 1000));
    ctx.param("max_range", c.max_range, "Points farther than this are dropped", "m",
              Range::positive(1e4));
    ctx.param("self_box", c.self_box, "Drop points inside the self box (mast)");
    ctx.param("self_box_min", box_min_, "Self box min corner [x,y,z], LiDAR frame", "m");
    ctx.param("self_box_max", box_max_, "Self box max corner [x,y,z], LiDAR frame", "m");
    ctx.param("self_sphere", c.self_sphere, "Drop points inside the self sphere (shell)");
    ctx.param("self_sphere_centre", sphere_c_, "Self sphere centre [x,y,z], LiDAR frame", "m");
    ctx.param("self_sphere_radius", c.self_sphere_radius, "Self sphere radius", "m",
              Range::closed(0, 100));
    ctx.param("max_time_span", c.max_time_span, "Points with t outside [0, span] are dropped", "s",
              Range::positive(3600));
    ctx.param("reject_nonmonotonic", c.reject_nonmonotonic,
              "Reject frames whose point times go backwards (else sort)");
    ctx.choice_param("downsample", c.downsample, {"none", "voxel", "skip"},
                     "Optional downsampling");
    ctx.param("voxel", c.voxel, "Voxel edge for downsample=voxel (0: off)", "m",
              Range::closed(0, 100));
    ctx.param("skip", c.skip, "Keep every n-th point for downsample=skip", "points",
              Range::closed(1, 1e6));
    ctx.param("mount_axis", mount_axis_,
              "Rotating mount: spin axis [x,y,z] in the fixed mount frame; [0,0,0] = none", "");
    ctx.param("mount_rate", mount_.rate,
              "Rotating mount: spin rate, angle = mount_rate * (stamp + t)", "rad/s");
    ctx.param("mount_frame", mount_frame_, "frame_id of the output when a rotating mount is set");
    ctx.param("min_points", min_points_, "Frames with fewer cleaned points are not published",
              "points", Range::at_least(0));
    ctx.param("report_period", report_period_, "Diagnostics period", "s",
              Range::closed(1e-3, 3600));
    const auto vec3 = [&](const char* key, const std::vector<double>& v,
                          std::array<double, 3>& out) {
      if (v.size() != 3)
        ctx.fail_param(key, "needs 3 numbers [x, y, z], got " + std::to_string(v.size()));
      out = {v[0], v[1], v[2]};
    };
    vec3("self_box_min", box_min_, c.self_box_min);
    vec3("self_box_max", box_max_, c.self_box_max);
    vec3("self_sphere_centre", sphere_c_, c.self_sphere_centre);
    vec3("mount_axis", mount_axis_, mount_.axis);
    for (double a : mount_.axis)
      if (!std::isfinite(a)) ctx.fail_param("mount_axis", "must be finite");
    if (!std::isfinite(mount_.rate)) ctx.fail_param("mount_rate", "must be finite");
    derotator_ = MountDerotator(mount_);
    if (c.max_range <= c.blind)
      ctx.fail_param("max_range", "must exceed blind (" + std::to_string(c.blind) + " m)");
    filter_ = CloudFilter(c);
    pub_ = ctx.publish<sensor_msgs::msg::PointCloud2>(output_, Qos::sensor());
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        input_, [this](const auto& m) { on_cloud(*m); }, Qos::sensor());
    ctx.timer(report_period_, [this] { report(); });
  }

 private:
  void on_cloud(const sensor_msgs::msg::PointCloud2& m) {
    ++count_["frames_in"];
    std::string why;
    auto view = CloudView::make(m, &why);
    if (!view) {
      reject("malformed", why);
      return;
    }
    if (!view->has_time()) {
      reject("no_time_field", "field 't' missing");
      return;
    }
    raw_.resize(view->size());
    if (view->packed()) {
      std::memcpy(raw_.data(), view->packed(), view->size() * sizeof(RawPoint));
    } else {
      for (std::size_t i = 0; i < view->size(); ++i) {
        const auto p = view->point(i);
        raw_[i] = {p.x, p.y, p.z, p.intensity, p.t};
      }
    }
    if (derotator_.enabled()) {
      const double stamp =
          double(m.header().stamp().sec()) + 1e-9 * double(m.header().stamp().nanosec());
      count_["points_derotated"] += derotator_.apply(stamp, raw_);
    }
    const CloudFilterStats st = filter_.apply(raw_, clean_);
    count_["points_in"] += st.in;
    count_["points_out"] += st.out;
    count_["drop_nonfinite"] += st.nonfinite;
    count_["drop_zero"] += st.zero;
    count_["drop_blind"] += st.blind;
    count_["drop_self"] += st.self;
    count_["drop_range"] += st.range;
    count_["drop_bad_time"] += st.bad_time;
    count_["drop_downsampled"] += st.downsampled;
    count_["time_inversions"] += st.nonmonotonic;
    if (st.sorted) ++count_["frames_sorted"];
    if (st.rejected) return reject("nonmonotonic", st.why);
    if (static_cast<int>(clean_.size()) < min_points_)
      return reject("too_few_points", std::to_string(clean_.size()) + " points left");
    static_assert(sizeof(RawPoint) == sizeof(PointXYZIT));
    std::vector<PointXYZIT> out(clean_.size());
    std::memcpy(out.data(), clean_.data(), clean_.size() * sizeof(RawPoint));
    const std::string frame = derotator_.enabled()            ? mount_frame_
                              : m.header().frame_id().empty() ? "lidar"
                                                              : m.header().frame_id();
    auto msg = make_cloud(out, frame, m.header().stamp().sec(), m.header().stamp().nanosec());
    pub_.publish(std::move(msg));
    ++count_["frames_out"];
  }

  void reject(const std::string& reason, const std::string& why) {
    ++count_["reject_" + reason];
    last_reject_ = reason + ": " + why;
    ctx_->log().debug("frame rejected ({}): {}", reason, why);
  }

  void report() {
    std::vector<std::pair<std::string, double>> c;
    for (const auto& [k, v] : count_) c.emplace_back(k, static_cast<double>(v));
    const bool bad = !last_reject_.empty();
    ctx_->report(bad ? DiagLevel::Warn : DiagLevel::Ok,
                 bad ? "rejected frames, last: " + last_reject_ : "ok", c);
    last_reject_.clear();
  }

  Context* ctx_{nullptr};
  CloudFilterConfig cfg_;
  CloudFilter filter_;
  MountConfig mount_;
  MountDerotator derotator_;
  std::vector<double> mount_axis_{0.0, 0.0, 0.0};
  std::string mount_frame_{"lidar_mount"};
  std::string input_{"lidar/raw"}, output_{"lidar/points"};
  std::vector<double> box_min_{-0.06, -0.06, -0.20}, box_max_{0.06, 0.06, 0.0},
      sphere_c_{0.0, 0.0, -0.175};
  int min_points_{10};
  double report_period_{1.0};
  Publisher<sensor_msgs::msg::PointCloud2> pub_;
  std::vector<RawPoint> raw_, clean_;
  std::map<std::string, std::uint64_t> count_;
  std::string last_reject_;
};

}  // namespace peral::lidar_ingest

PERAL_REGISTER_COMPONENT(
    peral::lidar_ingest::LidarIngestComponent, "lidar_ingest",
    "Cleans raw LiDAR frames: invalid/blind/self/range filter, time sort, downsampling")
