// cloud_preview: runs on the robot. A remote station must never get the full clouds (400 kB at
// 10 Hz saturates a radio link), so this publishes `cloud/preview`: the latest registered cloud,
// voxel-downsampled, at most `max_points` (20 B each: <= 100 kB) and at most `rate` Hz.
#include "peral/component.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"
#include "peral/station/voxel_preview.hpp"

namespace peral::station {

class CloudPreviewComponent : public Component {
 public:
  struct Config {
    std::string input{"cloud/registered"};  ///< cloud to preview
    double voxel{0.1};                      ///< [m] one point per voxel
    int max_points{4800};                   ///< points per preview (20 B each)
    double rate{2.0};                       ///< [Hz] previews per second at most
  };

  void configure(Context& ctx) override {
    ctx.param("input", cfg_.input, "Cloud to preview");
    ctx.param("voxel", cfg_.voxel, "Voxel size (one point per voxel)", "m");
    ctx.param("max_points", cfg_.max_points, "Points per preview at most (20 B each)");
    ctx.param("rate", cfg_.rate, "Previews per second at most", "Hz");
    if (!(cfg_.voxel > 0)) ctx.fail_param("voxel", "must be > 0");
    if (cfg_.max_points < 1 || cfg_.max_points > 5000)
      ctx.fail_param("max_points", "must be in 1..5000 (<= 100 kB)");
    if (!(cfg_.rate > 0) || cfg_.rate > 2.0) ctx.fail_param("rate", "must be in (0, 2] Hz");
    pub_ = ctx.publish<sensor_msgs::msg::PointCloud2>("cloud/preview", Qos::sensor(2));
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        cfg_.input,
        [this](const std::shared_ptr<const sensor_msgs::msg::PointCloud2>& m) { latest_ = m; },
        Qos::sensor(2));
    ctx.timer(1.0 / cfg_.rate, [this] { publish(); });
  }

 private:
  void publish() {
    if (!latest_) return;
    auto view = CloudView::make(*latest_);
    std::shared_ptr<const sensor_msgs::msg::PointCloud2> m = std::move(latest_);
    latest_.reset();
    if (!view) return;
    std::vector<PreviewPoint> in(view->size());
    for (std::size_t i = 0; i < view->size(); ++i) {
      auto p = view->xyz(i);
      in[i] = {p.x(), p.y(), p.z(), view->intensity(i)};
    }
    auto r = voxel_preview(in, cfg_.voxel, static_cast<std::size_t>(cfg_.max_points));
    std::vector<PointXYZIT> out;
    out.reserve(r.points.size());
    for (auto& p : r.points) out.push_back({p.x, p.y, p.z, p.intensity, 0.f});
    pub_.publish(make_cloud(out, m->header().frame_id(), m->header().stamp().sec(),
                            m->header().stamp().nanosec()));
  }

  Config cfg_;
  Publisher<sensor_msgs::msg::PointCloud2> pub_;
  std::shared_ptr<const sensor_msgs::msg::PointCloud2> latest_;
};

}  // namespace peral::station

PERAL_REGISTER_COMPONENT(
    peral::station::CloudPreviewComponent, "cloud_preview",
    "Bounded cloud for a remote station: voxel-downsampled cloud/preview, <= 100 kB at <= 2 Hz")
