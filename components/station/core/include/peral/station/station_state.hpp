#pragma once
// What the operator's browser view shows, accumulated from the robot's topics (already decoded
// into plain structs, no DDS here), and rendered as JSON. Times: `t` is the station's own clock
// (steady seconds), used for rates and staleness; robot times come from message stamps.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "peral/station/top_down_map.hpp"

namespace peral::station {

struct StationStateOptions {
  double stale_after{3.0};        ///< [s] a topic silent this long (and 3 periods) is stale
  double rate_window{5.0};        ///< [s] receive-rate window
  double trail_step{0.02};        ///< [m] trail points at least this far apart
  std::size_t max_trail{20000};   ///< points kept (oldest dropped)
  std::size_t max_history{2000};  ///< completeness samples kept (decimated by 2 when full)
};

struct Pose2D {
  double x{0}, y{0}, z{0}, yaw{0};
};

struct TargetView {
  std::uint32_t id{0};
  double x{0}, y{0}, z{0};
  double length{0}, width{0}, height{0}, yaw{0};
  double confidence{0};
  double first_seen{0};  ///< [s] robot time the target was first seen
  bool confirmed{false};
  bool retracted{false};
};

struct ExcitationView {
  int mode{0};  ///< 0 off, 1 fixed, 2 adaptive
  double amplitude{0}, added_v{0}, added_w{0}, predicted_pitch{0};
};

class StationState {
 public:
  explicit StationState(StationStateOptions opt = {}) : opt_(opt) {}

  /// Count one received sample (rates, staleness); `latched` topics are never stale.
  void on_topic(const std::string& topic, double t, bool latched = false);
  void on_odom(const Pose2D& p, double robot_time, double t);
  void on_reference(const std::vector<std::pair<double, double>>& xy, const std::string& name);
  void on_plan(const std::vector<std::pair<double, double>>& xy);
  void on_excitation(const ExcitationView& e);
  void on_targets(const std::vector<TargetView>& targets, double t);
  void on_stats(double completeness, double near_ground, std::uint32_t occupied,
                std::uint32_t reference_voxels, double robot_time);
  void on_diagnostics(const std::string& component, int level, const std::string& text, double t);
  void on_map(TopDownGrid grid);
  void set_info(const std::string& key, const std::string& value) { info_[key] = value; }

  /// Everything but the map, with ages and stale flags as of `t`.
  std::string state_json(double t) const;
  /// The latest top-down map (version increments on each on_map).
  std::string map_json() const;
  std::uint64_t map_version() const { return map_version_; }
  std::size_t restarts() const { return restarts_; }

 private:
  struct TopicStat {
    std::deque<double> times;
    double last{-1};
    bool latched{false};
    std::uint64_t count{0};
  };
  struct Health {
    int level{0};
    std::string text;
    double last{0};
  };
  struct Sample {
    double t, completeness, near_ground;
    std::uint32_t occupied;
  };
  bool stale(const TopicStat& s, double t) const;

  StationStateOptions opt_;
  std::map<std::string, TopicStat> topics_;
  bool have_pose_{false};
  Pose2D pose_;
  double pose_time_{0};
  std::vector<std::pair<double, double>> trail_, reference_, plan_;
  std::string reference_name_;
  ExcitationView excitation_;
  bool have_excitation_{false};
  std::map<std::uint32_t, TargetView> targets_;  // every target ever reported, by id
  std::map<std::uint32_t, double> target_seen_;  // station time each was last reported
  std::vector<Sample> history_;
  std::uint32_t reference_voxels_{0};
  std::map<std::string, Health> health_;
  TopDownGrid map_;
  std::uint64_t map_version_{0};
  std::size_t restarts_{0};
  std::map<std::string, std::string> info_;
};

}  // namespace peral::station
