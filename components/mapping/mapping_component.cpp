// mapping component: cloud/registered (+ odom for the sensor origin) -> OctoMap, map/stats
// (completeness against an optional reference), map/octomap (latched), targets, map files.
//
// Sensor origin (`sensor_origin_from`): "odom" (default) takes the odom sample nearest to the
// cloud's frame end (stamp + last point offset) and adds `lidar_offset` rotated by its
// orientation (odom orientation = LiDAR attitude); "fixed" uses `fixed_origin` (tests, static
// scanners). Clouds must be in "world" (or carry an empty frame_id).
// Saving: on stop, every `save_period` s (0 = off), and on demand by a std_msgs/Header on
// `map/save` (frame_id: optional output base path overriding `output`).
#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <fstream>
#include <memory>
#include <optional>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/mapping/atomic_file.hpp"
#include "peral/mapping/completeness_tracker.hpp"
#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/map_files.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/target_tracker.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

namespace peral::mapping {

class MappingComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    auto& m = cfg_.mapper;
    ctx.param("resolution", m.resolution, "Octree leaf size", "m", Range::positive(1.0));
    ctx.param("max_range", m.max_range, "Returns farther are not occupied (their rays still carve)",
              "m", Range::positive(1e3));
    ctx.param("min_range", m.min_range, "Closer returns (the robot itself) are dropped", "m",
              Range::closed(0, 1e3));
    ctx.param("carve", m.carve, "Free-space ray carving");
    ctx.param("carve_rays", m.carve_rays,
              "Free-space rays per frame, rotating subset (0 = every point)", "",
              Range::closed(0, 1e7));
    ctx.param("carve_range", m.carve_range, "Free space is carved this far at most", "m",
              Range::closed(0, 1e3));
    ctx.param("carve_end_margin", m.carve_end_margin, "Stop carving this short of the endpoint",
              "m", Range::closed(0, 10.0));
    ctx.param("see_through", m.see_through,
              "Clear occupied voxels every ray sees through (moving objects)");
    ctx.param("see_through_after", m.see_through_after,
              "see_through clears only voxels not hit for this long (< 0: any occupied voxel)", "s",
              Range::closed(-1.0, 60.0));
    ctx.param("see_through_range", m.see_through_range,
              "Rays are walked this far at most for see_through", "m", Range::closed(0, 1e3));
    ctx.choice_param("sensor_origin_from", cfg_.origin_from, {"odom", "fixed"},
                     "Where the ray origin comes from");
    ctx.param("lidar_offset", cfg_.lidar_offset,
              "LiDAR origin relative to the odom position, odom-attitude frame", "m",
              Range::closed(-10.0, 10.0));
    ctx.param("fixed_origin", cfg_.fixed_origin,
              "Ray origin in world when sensor_origin_from = fixed", "m", Range::closed(-1e5, 1e5));
    ctx.param("odom_max_age", cfg_.odom_max_age,
              "Drop clouds without an odom sample this close in time", "s", Range::positive(60.0));
    ctx.param("reference", cfg_.reference,
              "Reference map (.bt/.ot/.pcd) for completeness; empty = none");
    ctx.param("eval_resolution", cfg_.eval_resolution,
              "Completeness resolution (0 = map resolution)", "m", Range::closed(0, 100.0));
    ctx.param("floor_height", cfg_.completeness.floor_height, "World z of the floor", "m",
              Range::closed(-1e4, 1e4));
    ctx.param("near_ground_max", cfg_.completeness.near_ground_max,
              "Top of the near-ground band above the floor", "m", Range::positive(100.0));
    ctx.param("stats_period", cfg_.stats_period, "map/stats period", "s", Range::positive(3600.0));
    ctx.param("octomap_period", cfg_.octomap_period, "map/octomap period (only when changed)", "s",
              Range::positive(3600.0));
    ctx.param("output", cfg_.output,
              "Output base path: writes <output>.bt and <output>.pcd (empty = no save)");
    ctx.param("save_period", cfg_.save_period, "Periodic save (0 = only on stop / on demand)", "s",
              Range::closed(0, 86400.0));
    ctx.param("completeness_csv", cfg_.completeness_csv,
              "Write C over time (t, C, C_near) here on stop");
    ctx.param("detector", cfg_.detector, "Run the ground-target detector");
    ctx.param("detect_period", cfg_.detect_period, "Detector period", "s", Range::positive(3600.0));
    ctx.param("detect_radius", cfg_.detect_radius, "Detector looks this far around the robot", "m",
              Range::positive(1e3));
    ctx.param("detect_dirty_only", cfg_.detect_dirty_only,
              "Re-run the detector only when a voxel in its box changed state (else reuse the last "
              "pass)");
    auto& d = cfg_.det;
    ctx.param("target_length", cfg_.target_length, "Lying-person long axis [min, max]", "m",
              Range::closed(0, 100.0));
    ctx.param("target_width", cfg_.target_width, "Lying-person short axis [min, max]", "m",
              Range::closed(0, 100.0));
    ctx.param("target_height", cfg_.target_height, "Lying-person top above ground [min, max]", "m",
              Range::closed(0, 100.0));
    ctx.param("band", cfg_.band, "Height band above local ground searched [min, max]", "m",
              Range::closed(-10.0, 10.0));
    ctx.param("cluster_tolerance", d.cluster_tolerance, "Euclidean clustering distance", "m",
              Range::positive(10.0));
    ctx.param("min_cluster_voxels", d.min_cluster_voxels, "Smallest cluster considered", "",
              Range::closed(1, 1e7));
    ctx.param("confirm_hits", cfg_.tracker.confirm_hits, "Detections needed to confirm a target",
              "", Range::closed(1, 1e6));
    ctx.param("max_ground_slope", d.max_slope_deg, "Steepest ground the detector follows", "deg",
              Range::closed(0, 90.0));

    auto pair = [&](const char* key, const std::vector<double>& v, double& lo, double& hi) {
      if (v.size() != 2 || !(v[0] <= v[1]))
        ctx.fail_param(key, "expected [min, max] with min <= max");
      lo = v[0];
      hi = v[1];
    };
    if (m.max_range <= m.min_range) ctx.fail_param("max_range", "must exceed min_range");
    if (cfg_.lidar_offset.size() != 3) ctx.fail_param("lidar_offset", "expected [x, y, z]");
    if (cfg_.fixed_origin.size() != 3) ctx.fail_param("fixed_origin", "expected [x, y, z]");
    pair("target_length", cfg_.target_length, d.length_min, d.length_max);
    pair("target_width", cfg_.target_width, d.width_min, d.width_max);
    pair("target_height", cfg_.target_height, d.height_min, d.height_max);
    pair("band", cfg_.band, d.band_min, d.band_max);
    d.voxel = m.resolution;
    d.floor_height = cfg_.completeness.floor_height;
    const double eval_res = cfg_.eval_resolution > 0 ? cfg_.eval_resolution : m.resolution;
    if (eval_res < m.resolution * (1 - 1e-9))
      ctx.fail_param("eval_resolution",
                     "finer than the map resolution " + std::to_string(m.resolution) + " m");

    stats_pub_ = ctx.publish<peral::msg::MapStats>("map/stats", Qos::state());
    octomap_pub_ = ctx.publish<peral::msg::Octomap>("map/octomap", Qos::latched());
    targets_pub_ = ctx.publish<peral::msg::GroundTargets>("targets", Qos::state());
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        "cloud/registered", [this](const auto& msg) { on_cloud(*msg); }, Qos::sensor(5));
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odom", [this](const auto& msg) { on_odom(*msg); }, Qos::state(50));
    ctx.subscribe<std_msgs::msg::Header>("map/save",
                                         [this](const auto& msg) { save(msg->frame_id()); });
    ctx.timer(cfg_.stats_period, [this] { publish_stats(); });
    ctx.timer(cfg_.octomap_period, [this] { publish_octomap(); });
    if (cfg_.detector) ctx.timer(cfg_.detect_period, [this] { detect(); });
    if (cfg_.save_period > 0) ctx.timer(cfg_.save_period, [this] { save(""); });

    if (ctx.dry_run()) return;
    if (!cfg_.reference.empty()) {
      auto ref = load_voxel_set(cfg_.reference, eval_res);
      if (!ref.ok) ctx.fail_param("reference", ref.error);
      ctx.log().info("reference '{}': {} voxels at {} m", cfg_.reference, ref.voxels.size(),
                     eval_res);
      eval_.emplace(std::move(ref.voxels), m.resolution, cfg_.completeness);
    }
    mapper_ = std::make_unique<OccupancyMapper>(m);
    detector_ = std::make_unique<GroundTargetDetector>(d);
    if (cfg_.detector) {  // heights inside voxels for the detector, same returns as the map's hits
      ReturnHeightsConfig h;
      h.voxel = m.resolution;
      h.min_range = m.min_range;
      h.max_range = m.max_range;
      h.z_min = cfg_.completeness.floor_height - 1.0;  // the detector's box (detect())
      h.z_max = cfg_.completeness.floor_height + 2.5;
      heights_.emplace(h);
    }
    tracker_ = std::make_unique<TargetTracker>(cfg_.tracker);
  }

  void stop() override {
    if (!mapper_) return;
    publish_stats();
    save("");
    if (!cfg_.completeness_csv.empty()) {
      std::string why;
      const bool ok = write_atomically(
          cfg_.completeness_csv,
          [&](std::ostream& o) {
            o << "t,completeness,completeness_near_ground,occupied_voxels,memory_bytes\n";
            for (const auto& s : history_)
              o << s.t << ',' << s.c << ',' << s.c_near << ',' << s.occupied << ',' << s.memory
                << '\n';
            return static_cast<bool>(o);
          },
          &why);
      if (!ok) ctx_->log().error("completeness_csv: {}", why);
    }
  }

 private:
  struct Config {
    MapperConfig mapper;
    std::string origin_from{"odom"};
    std::vector<double> lidar_offset{0.0, 0.0, 0.175};  ///< [m] sim default (platform.hpp)
    std::vector<double> fixed_origin{0.0, 0.0, 0.0};
    double odom_max_age{0.5};  ///< [s]
    std::string reference;
    double eval_resolution{0.0};  ///< [m] 0 = map resolution
    CompletenessConfig completeness;
    double stats_period{1.0};    ///< [s]
    double octomap_period{5.0};  ///< [s]
    std::string output;
    double save_period{0.0};  ///< [s]
    std::string completeness_csv;
    bool detector{true};
    double detect_period{1.0};  ///< [s]
    double detect_radius{8.0};  ///< [m]
    bool detect_dirty_only{true};
    std::vector<double> target_length{1.2, 2.0}, target_width{0.3, 0.8}, target_height{0.1, 0.4};
    std::vector<double> band{0.08, 0.6};
    DetectorConfig det;
    TrackerConfig tracker;
  };
  struct OdomSample {
    std::int64_t t_ns;
    Eigen::Isometry3d pose;
  };
  struct HistoryRow {
    double t, c, c_near;
    std::size_t occupied, memory;
  };

  void on_odom(const nav_msgs::msg::Odometry& msg) {
    odom_.push_back({from_msg(msg.header().stamp()).ns, to_eigen(msg.pose().pose())});
    while (odom_.size() > 200) odom_.pop_front();
  }

  std::optional<Eigen::Vector3f> origin_for(std::int64_t t_ns) {
    if (cfg_.origin_from == "fixed")
      return Eigen::Vector3d(cfg_.fixed_origin[0], cfg_.fixed_origin[1], cfg_.fixed_origin[2])
          .cast<float>();
    const OdomSample* best = nullptr;
    for (const auto& s : odom_)
      if (!best || std::llabs(s.t_ns - t_ns) < std::llabs(best->t_ns - t_ns)) best = &s;
    if (!best || std::llabs(best->t_ns - t_ns) > static_cast<std::int64_t>(cfg_.odom_max_age * 1e9))
      return {};
    const Eigen::Vector3d off(cfg_.lidar_offset[0], cfg_.lidar_offset[1], cfg_.lidar_offset[2]);
    return (best->pose * off).cast<float>();
  }

  void on_cloud(const sensor_msgs::msg::PointCloud2& msg) {
    std::string why;
    auto view = CloudView::make(msg, &why);
    if (!view) {
      ++bad_clouds_;
      warn_once(bad_warned_, "cloud/registered rejected: " + why);
      return;
    }
    if (!msg.header().frame_id().empty() && msg.header().frame_id() != "world") {
      ++wrong_frame_;
      warn_once(frame_warned_,
                "cloud/registered in frame '" + msg.header().frame_id() + "', expected 'world'");
      return;
    }
    float t_end = 0.f;
    points_.resize(view->size());
    for (std::size_t i = 0; i < view->size(); ++i) {
      points_[i] = view->xyz(i);
      if (std::isfinite(view->time(i))) t_end = std::max(t_end, view->time(i));
    }
    const std::int64_t stamp =
        from_msg(msg.header().stamp()).ns + static_cast<std::int64_t>(t_end * 1e9);
    const auto origin = origin_for(stamp);
    if (!origin) {
      ++no_origin_;
      return;
    }
    robot_ = *origin;
    const auto r = mapper_->insert(points_, *origin, static_cast<double>(stamp) * 1e-9);
    if (heights_) heights_->add(points_, *origin);
    non_finite_ += r.non_finite;
    if (r.non_finite > 0) ++clouds_with_nan_;
    octomap_dirty_ = true;
  }

  void publish_stats() {
    if (!mapper_) return;
    const auto counts = mapper_->voxel_counts();
    peral::msg::MapStats s;
    s.header(make_header(ctx_->now(), "world"));
    s.resolution(mapper_->config().resolution);
    s.occupied_voxels(static_cast<std::uint32_t>(counts.occupied));
    s.free_voxels(static_cast<std::uint32_t>(counts.free));
    s.memory_bytes(mapper_->memory_bytes());
    s.frames_inserted(static_cast<std::uint32_t>(mapper_->frames()));
    s.completeness(-1.0);
    s.completeness_near_ground(-1.0);
    if (eval_) {
      // Incremental: apply the occupancy flips since the last tick (a full recount only when
      // the journal no longer holds them, or in plain mode).
      const auto batch = mapper_->changes_since(eval_cursor_);
      if (batch.complete)
        eval_->apply(batch.changes);
      else
        eval_->rebuild(mapper_->tree());
      eval_cursor_ = batch.next;
      const auto c = eval_->result();
      s.reference_voxels(static_cast<std::uint32_t>(c.reference_voxels));
      s.resolution(c.resolution);
      if (c.ok) {
        s.completeness(c.completeness);
        s.completeness_near_ground(c.completeness_near_ground);
      }
    }
    history_.push_back({static_cast<double>(ctx_->now().ns) * 1e-9, s.completeness(),
                        s.completeness_near_ground(), counts.occupied, mapper_->memory_bytes()});
    stats_pub_.publish(std::move(s));
    const auto lvl =
        (bad_clouds_ + wrong_frame_ + no_origin_) > 0 ? DiagLevel::Warn : DiagLevel::Ok;
    ctx_->report(lvl, "mapping",
                 {{"frames", double(mapper_->frames())},
                  {"bad_clouds", double(bad_clouds_)},
                  {"wrong_frame", double(wrong_frame_)},
                  {"no_origin", double(no_origin_)},
                  {"non_finite_points", double(non_finite_)},
                  {"clouds_with_nan", double(clouds_with_nan_)},
                  {"targets_confirmed", double(confirmed_events_)},
                  {"targets_retracted", double(retracted_events_)},
                  {"detector_clean_passes", double(clean_passes_)}});
  }

  void publish_octomap() {
    if (!mapper_ || !octomap_dirty_) return;
    mapper_->finish();
    // Serialising the tree costs ~1 s of a 60 s run; with no reader it stays dirty instead, so
    // a reader that joins later (a station over DDS) gets the map within one period. The mapper
    // writes again only the parts of the stream that changed (write_binary_data()).
    if (octomap_pub_.subscribers() == 0) return;
    peral::msg::Octomap m;
    m.header(make_header(ctx_->now(), "world"));
    m.resolution(mapper_->config().resolution);
    m.data() = mapper_->write_binary_data();  // = OcTree::writeBinaryData's bytes
    octomap_pub_.publish(std::move(m));
    octomap_dirty_ = false;
  }

  void detect() {
    if (!mapper_ || mapper_->frames() == 0) return;
    // The box around the robot snaps to a 1 m grid, so that it stays the same while the robot
    // moves within a tile: the detector is a function of the map inside it, and a pass whose box
    // holds no voxel that changed state since the last one reuses that pass's detections.
    const float r = static_cast<float>(cfg_.detect_radius),
                fz = static_cast<float>(cfg_.completeness.floor_height);
    const Eigen::Vector3f lo(std::floor(robot_.x()) - r, std::floor(robot_.y()) - r, fz - 1.0f),
        hi(std::floor(robot_.x()) + 1.0f + r, std::floor(robot_.y()) + 1.0f + r, fz + 2.5f);
    const auto& tree = mapper_->tree();
    const VoxelQuery query = [&tree](const Eigen::Vector3f& p) {
      const auto* n = tree.search(double(p.x()), double(p.y()), double(p.z()));
      return !n                       ? VoxelState::Unknown
             : tree.isNodeOccupied(n) ? VoxelState::Occupied
                                      : VoxelState::Free;
    };
    const auto batch = mapper_->changes_since(change_cursor_);
    change_cursor_ = batch.next;
    heights_->forget_freed(batch.changes);  // returns of what the map no longer holds
    bool dirty =
        !cfg_.detect_dirty_only || !batch.complete || !last_box_ || !last_box_->isApprox(lo);
    for (std::size_t i = 0; !dirty && i < batch.changes.size(); ++i) {
      const auto c = tree.keyToCoord(batch.changes[i].key);
      dirty = c.x() >= lo.x() && c.y() >= lo.y() && c.z() >= lo.z() && c.x() <= hi.x() &&
              c.y() <= hi.y() && c.z() <= hi.z();
    }
    if (dirty) {
      last_detections_ =
          detector_->detect(mapper_->occupied_centres(lo, hi), query, &*heights_).detections;
      last_box_ = lo;
    } else {
      ++clean_passes_;
    }
    const auto now = ctx_->now();
    const auto ev = tracker_->update(last_detections_, now.ns, query);
    for (auto id : ev.confirmed) {
      const auto& t = *tracker_->find(id);
      ctx_->log().info(
          "ground target {} confirmed at ({:.2f}, {:.2f}, {:.2f}) extent {:.2f} x {:.2f} x {:.2f} "
          "m, cues {} (profile step {:.3f} m, contrast {:.2f}, flat top {:.2f}, end {:.2f}{}){}",
          id, t.det.position.x(), t.det.position.y(), t.det.position.z(), t.det.extent.x(),
          t.det.extent.y(), t.det.extent.z(), t.det.shape.cues, t.det.shape.profile_step,
          t.det.shape.contrast, t.det.shape.flat_top, t.det.shape.end_width_ratio,
          t.det.shape.end_observed ? "" : " unobserved", t.det.split ? " (split)" : "");
      ++confirmed_events_;
    }
    for (auto id : ev.retracted) {
      const auto& t = *tracker_->find(id);
      ctx_->log().info(
          "ground target {} retracted at ({:.2f}, {:.2f}): {:.0f} % of its voxels still occupied",
          id, t.det.position.x(), t.det.position.y(), 100.0 * t.support);
      ++retracted_events_;
    }
    peral::msg::GroundTargets out;
    out.header(make_header(now, "world"));
    auto stamp = [](std::int64_t ns) { return to_msg(Time{std::max<std::int64_t>(ns, 0)}); };
    for (const auto& t : tracker_->tracks()) {
      peral::msg::GroundTarget g;
      g.id(t.id);
      g.position().x(t.det.position.x());
      g.position().y(t.det.position.y());
      g.position().z(t.det.position.z());
      g.extent(to_msg_vec(t.det.extent));
      g.yaw(t.det.yaw);
      g.confidence(t.confidence);
      g.first_seen(to_msg(Time{t.first_seen_ns}));
      g.confirmed(t.confirmed());
      g.retracted(t.state == TrackState::Retracted);
      g.confirmed_at(stamp(t.confirmed_ns));
      g.retracted_at(stamp(t.retracted_ns));
      g.last_seen(to_msg(Time{t.last_seen_ns}));
      out.targets().push_back(g);
    }
    targets_pub_.publish(std::move(out));
  }

  void save(const std::string& override_base) {
    const std::string base = override_base.empty() ? cfg_.output : override_base;
    if (!mapper_ || base.empty()) return;
    mapper_->finish();
    std::string why;
    if (!write_octree(mapper_->tree(), base + ".bt", &why)) ctx_->log().error("map save: {}", why);
    if (!write_pcd(base + ".pcd", mapper_->occupied_centres(), &why))
      ctx_->log().error("map save: {}", why);
    else
      ctx_->log().info("map saved to {}.bt / {}.pcd ({} frames)", base, base, mapper_->frames());
  }

  void warn_once(bool& flag, const std::string& text) {
    if (flag) return;
    flag = true;
    ctx_->log().warn("{}", text);
  }

  Context* ctx_{nullptr};
  Config cfg_;
  std::unique_ptr<OccupancyMapper> mapper_;
  std::unique_ptr<GroundTargetDetector> detector_;
  std::unique_ptr<TargetTracker> tracker_;
  std::optional<ReturnHeights> heights_;  ///< detector only
  std::optional<CompletenessTracker> eval_;
  std::uint64_t eval_cursor_{0};
  Publisher<peral::msg::MapStats> stats_pub_;
  Publisher<peral::msg::Octomap> octomap_pub_;
  Publisher<peral::msg::GroundTargets> targets_pub_;
  std::deque<OdomSample> odom_;
  std::vector<Eigen::Vector3f> points_;
  std::vector<HistoryRow> history_;
  Eigen::Vector3f robot_{Eigen::Vector3f::Zero()};
  bool octomap_dirty_{false}, bad_warned_{false}, frame_warned_{false};
  std::size_t bad_clouds_{0}, wrong_frame_{0}, no_origin_{0}, non_finite_{0}, clouds_with_nan_{0};
  std::size_t confirmed_events_{0}, retracted_events_{0}, clean_passes_{0};
  std::uint64_t change_cursor_{0};           ///< mapper change journal read up to here
  std::optional<Eigen::Vector3f> last_box_;  ///< lower corner of the last computed pass's box
  std::vector<Detection> last_detections_;
};

}  // namespace peral::mapping

PERAL_REGISTER_COMPONENT(
    peral::mapping::MappingComponent, "mapping",
    "OctoMap map from cloud/registered, completeness vs a reference, lying-person detector")
