#include "peral/station/station_state.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace peral::station {

using nlohmann::json;

namespace {
json polyline(const std::vector<std::pair<double, double>>& v) {
  json a = json::array();
  for (auto& [x, y] : v) a.push_back({std::round(x * 1000) / 1000, std::round(y * 1000) / 1000});
  return a;
}
}  // namespace

void StationState::on_topic(const std::string& topic, double t, bool latched) {
  auto& s = topics_[topic];
  s.times.push_back(t);
  while (!s.times.empty() && s.times.front() < t - opt_.rate_window) s.times.pop_front();
  s.last = t;
  s.latched = latched;
  ++s.count;
}

void StationState::on_odom(const Pose2D& p, double robot_time, double t) {
  // A robot restart shows up as its clock going back: keep showing it, start a new trail.
  if (have_pose_ && robot_time + 1.0 < pose_time_) {
    trail_.clear();
    history_.clear();
    ++restarts_;
  }
  if (trail_.empty() ||
      std::hypot(p.x - trail_.back().first, p.y - trail_.back().second) >= opt_.trail_step) {
    trail_.emplace_back(p.x, p.y);
    if (trail_.size() > opt_.max_trail)
      trail_.erase(trail_.begin(), trail_.begin() + static_cast<long>(trail_.size() / 4));
  }
  pose_ = p;
  pose_time_ = robot_time;
  have_pose_ = true;
  (void)t;
}

void StationState::on_reference(const std::vector<std::pair<double, double>>& xy,
                                const std::string& name) {
  reference_ = xy;
  reference_name_ = name;
}
void StationState::on_plan(const std::vector<std::pair<double, double>>& xy) {
  plan_ = xy;
}
void StationState::on_excitation(const ExcitationView& e) {
  excitation_ = e;
  have_excitation_ = true;
}

void StationState::on_targets(const std::vector<TargetView>& targets, double t) {
  // Keep targets the detector stops reporting (marked dropped), so the operator still sees them.
  for (auto& x : targets) {
    targets_[x.id] = x;
    target_seen_[x.id] = t;
  }
}

void StationState::on_stats(double completeness, double near_ground, std::uint32_t occupied,
                            std::uint32_t reference_voxels, double robot_time) {
  reference_voxels_ = reference_voxels;
  if (history_.size() >=
      opt_.max_history) {  // keep every second sample: bounded, whole run visible
    std::vector<Sample> k;
    for (std::size_t i = 0; i < history_.size(); i += 2) k.push_back(history_[i]);
    history_.swap(k);
  }
  history_.push_back({robot_time, completeness, near_ground, occupied});
}

void StationState::on_diagnostics(const std::string& component, int level, const std::string& text,
                                  double t) {
  auto& h = health_[component];
  h.level = level;
  h.text = text;
  h.last = t;
}

void StationState::on_map(TopDownGrid grid) {
  map_ = std::move(grid);
  ++map_version_;
}

bool StationState::stale(const TopicStat& s, double t) const {
  if (s.latched || s.last < 0) return false;
  double age = t - s.last;
  double period = s.times.size() >= 2
                      ? (s.times.back() - s.times.front()) / static_cast<double>(s.times.size() - 1)
                      : 0;
  return age > std::max(opt_.stale_after, 3 * period);
}

std::string StationState::state_json(double t) const {
  json j;
  j["time"] = t;
  j["info"] = info_;
  auto age_of = [&](const std::string& topic) -> double {
    auto it = topics_.find(topic);
    return it == topics_.end() || it->second.last < 0 ? -1 : t - it->second.last;
  };
  auto stale_of = [&](const std::string& topic) {
    auto it = topics_.find(topic);
    return it == topics_.end() || stale(it->second, t);
  };
  if (have_pose_)
    j["pose"] = {{"x", pose_.x},
                 {"y", pose_.y},
                 {"z", pose_.z},
                 {"yaw", pose_.yaw},
                 {"robot_time", pose_time_},
                 {"age", age_of("odom")},
                 {"stale", stale_of("odom")}};
  else
    j["pose"] = nullptr;
  j["trail"] = polyline(trail_);
  j["reference"] = {{"name", reference_name_}, {"points", polyline(reference_)}};
  j["plan"] = polyline(plan_);
  if (have_excitation_)
    j["excitation"] = {{"mode", excitation_.mode},
                       {"amplitude", excitation_.amplitude},
                       {"added_v", excitation_.added_v},
                       {"added_w", excitation_.added_w},
                       {"predicted_pitch", excitation_.predicted_pitch},
                       {"stale", stale_of("controller/excitation")}};
  else
    j["excitation"] = nullptr;
  json targets = json::array();
  for (auto& [id, x] : targets_) {
    double last = target_seen_.at(id);
    bool dropped = topics_.count("targets") && topics_.at("targets").last > last;
    targets.push_back({{"id", id},
                       {"x", x.x},
                       {"y", x.y},
                       {"z", x.z},
                       {"length", x.length},
                       {"width", x.width},
                       {"height", x.height},
                       {"yaw", x.yaw},
                       {"confidence", x.confidence},
                       {"first_seen", x.first_seen},
                       {"confirmed", x.confirmed},
                       {"retracted", x.retracted},
                       {"dropped", dropped}});
  }
  j["targets"] = targets;
  json hist = json::array();
  for (auto& s : history_) hist.push_back({s.t, s.completeness, s.near_ground, s.occupied});
  j["completeness"] = {{"reference_voxels", reference_voxels_}, {"history", hist}};
  json health = json::array();
  for (auto& [name, h] : health_)
    health.push_back({{"component", name},
                      {"level", h.level},
                      {"text", h.text},
                      {"age", t - h.last},
                      {"stale", t - h.last > std::max(10.0, 3 * opt_.stale_after)}});
  j["health"] = health;
  json topics = json::array();
  for (auto& [name, s] : topics_) {
    // Samples in the window over their span; 0 once the topic has been silent a whole window.
    double rate = 0;
    if (s.times.size() >= 2 && t - s.times.back() < opt_.rate_window &&
        s.times.back() > s.times.front())
      rate = static_cast<double>(s.times.size() - 1) / (s.times.back() - s.times.front());
    topics.push_back({{"topic", name},
                      {"rate", std::round(rate * 10) / 10},
                      {"count", s.count},
                      {"age", s.last < 0 ? -1 : t - s.last},
                      {"latched", s.latched},
                      {"stale", stale(s, t)}});
  }
  j["topics"] = topics;
  j["map_version"] = map_version_;
  j["restarts"] = restarts_;
  return j.dump();
}

std::string StationState::map_json() const {
  json j = {{"version", map_version_},
            {"resolution", map_.resolution},
            {"x0", map_.x0},
            {"y0", map_.y0},
            {"width", map_.width},
            {"height", map_.height},
            {"z_min", map_.z_min},
            {"z_max", map_.z_max},
            {"occupied", map_.occupied},
            {"cells", base64(map_.cells)}};
  return j.dump();
}

}  // namespace peral::station
