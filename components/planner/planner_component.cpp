// planner: trajectory mode publishes the reference x*(t) (latched, stamp = start time) and
// FINISHED when it is over; goal mode builds a costmap from map/octomap, plans with A* to `goal`,
// replans when the path gets blocked or the map changes, and publishes `plan` and a clear status.
#include <octomap/OcTree.h>

#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/planner/astar_planner.hpp"
#include "peral/planner/costmap_builder.hpp"
#include "peral/planner/goal_navigator.hpp"
#include "peral/planner/trajectory_generator.hpp"

namespace peral::planner {

namespace S = peral::msg::PlannerStatus_Constants;

class PlannerComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.choice_param("mode", mode_, {"trajectory", "goal"},
                     "Publish a reference trajectory, or plan to goals");
    status_pub_ = ctx.publish<peral::msg::PlannerStatus>("planner/status", Qos::state());
    if (mode_ == "trajectory")
      configure_trajectory(ctx);
    else
      configure_goal(ctx);
  }

 private:
  // ---------------- trajectory mode ----------------
  void configure_trajectory(Context& ctx) {
    auto& t = traj_cfg_;
    ctx.choice_param("shape", t.shape, {"figure8", "circle", "oval", "file"}, "Reference shape");
    // Bounds as TrajectoryGenerator validates them, declared so that `peral check` sees them too.
    ctx.param("speed", t.speed, "Cruise speed (0.4-0.6 in the experiments)", "m/s",
              Range::positive(2.0));
    ctx.param("accel", t.accel, "Peak acceleration of the smooth start/stop", "m/s^2",
              Range::positive(10.0));
    ctx.param("laps", t.laps, "Laps of a closed shape", "", Range::closed(1, 1000));
    ctx.param("origin_x", t.origin_x, "Start point x", "m");
    ctx.param("origin_y", t.origin_y, "Start point y", "m");
    ctx.param("heading", t.heading, "Start heading", "rad");
    ctx.param("figure8_diameter", t.figure8_diameter, "Diameter of each figure-8 circle", "m",
              Range::positive(1e3));
    ctx.param("circle_radius", t.circle_radius, "Circle radius", "m", Range::positive(1e3));
    ctx.param("oval_length", t.oval_length, "Oval (ellipse) length", "m", Range::positive(1e3));
    ctx.param("oval_width", t.oval_width, "Oval (ellipse) width", "m", Range::positive(1e3));
    ctx.param("sample_dt", t.sample_dt, "Reference sample spacing", "s", Range::positive(1.0));
    ctx.param("file", t.file, "shape=file: CSV of x,y world points");
    ctx.param("start_delay", start_delay_, "Trajectory starts this long after the first tick", "s",
              Range::closed(0, 3600));
    ctx.param("finish_margin", finish_margin_, "FINISHED this long after the reference ends", "s",
              Range::closed(0, 3600));
    ctx.param("shutdown_when_done", shutdown_when_done_,
              "Ask the host to stop when the trajectory is finished");
    ctx.param("origin_from_odom", origin_from_odom_,
              "Place the shape at the robot's first odom pose (overrides origin/heading)");
    if (origin_from_odom_)
      ctx.subscribe<nav_msgs::msg::Odometry>(
          "odom", [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& m) {
            const auto& p = m->pose().pose();
            const auto& q = p.orientation();
            const double yaw = std::atan2(2.0 * (q.x() * q.y() + q.z() * q.w()),
                                          1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
            if (std::isfinite(p.position().x()) && std::isfinite(p.position().y()) &&
                std::isfinite(yaw))
              first_odom_ = {p.position().x(), p.position().y(), yaw}, has_odom_ = true;
          });
    if (t.shape == "file" && t.file.empty())
      ctx.fail_param("file", "shape is 'file' but no file is given");
    ref_pub_ = ctx.publish<peral::msg::Reference>("reference", Qos::latched());
    // Also in a dry run: `peral check` validates what `peral run` does (it only reads `file`).
    traj_ = TrajectoryGenerator::generate(t);
    if (!traj_.ok) {
      const auto colon = traj_.error.find(':');
      const std::string key =
          colon != std::string::npos && colon < 12 && traj_.error.find('/') > colon
              ? traj_.error.substr(0, colon)
              : "file";
      ctx.fail_param(key, traj_.error);
    }
    ctx.timer(0.1, [this] { tick_trajectory(); });
  }

  void tick_trajectory() {
    const Time now = ctx_->now();
    if (!published_ && origin_from_odom_) {
      if (!has_odom_)
        return publish_status(S::IDLE, "waiting for odom to place the trajectory", {0, 0});
      traj_cfg_.origin_x = first_odom_[0], traj_cfg_.origin_y = first_odom_[1],
      traj_cfg_.heading = first_odom_[2];
      traj_ = TrajectoryGenerator::generate(traj_cfg_);
      if (!traj_.ok) return publish_status(S::IDLE, traj_.error, {0, 0});
    }
    if (!published_) {
      start_ = now + Time::from_sec(start_delay_);
      peral::msg::Reference r;
      r.header(make_header(start_, "world"));
      r.name(traj_cfg_.shape);
      std::vector<peral::msg::ReferenceSample> s;
      s.reserve(traj_.samples.size());
      for (const auto& q : traj_.samples) {
        peral::msg::ReferenceSample m;
        m.t(q.t), m.x(q.x), m.y(q.y), m.yaw(q.yaw), m.v(q.v), m.w(q.w);
        s.push_back(m);
      }
      r.samples(std::move(s));
      ref_pub_.publish(std::move(r));
      published_ = true;
      ctx_->log().info("reference {}: {:.2f} m, {:.1f} s, {} samples", traj_cfg_.shape,
                       traj_.length, traj_.duration, traj_.samples.size());
    }
    const double t = (now - start_).sec();
    const std::uint8_t st = t < 0                                  ? S::IDLE
                            : t <= traj_.duration + finish_margin_ ? S::FOLLOWING
                                                                   : S::FINISHED;
    publish_status(st,
                   st == S::FINISHED ? "trajectory finished"
                   : st == S::IDLE   ? "waiting for start"
                                     : "following " + traj_cfg_.shape,
                   {traj_cfg_.origin_x, traj_cfg_.origin_y});
    if (st == S::FINISHED && shutdown_when_done_ && !shutdown_sent_) {
      shutdown_sent_ = true;
      ctx_->request_shutdown("trajectory finished");
    }
  }

  // ---------------- goal mode ----------------
  void configure_goal(Context& ctx) {
    auto& c = cost_cfg_;
    ctx.param("resolution", c.resolution, "Costmap cell (0: OctoMap resolution)", "m");
    ctx.param("robot_radius", c.robot_radius, "Inflation radius (shell radius + margin)", "m");
    ctx.param("robot_height", c.robot_height, "Height band that collides", "m");
    ctx.param("step_height", c.step_height, "Higher steps are obstacles", "m");
    ctx.param("max_slope_deg", c.max_slope_deg, "Steeper ground is an obstacle", "deg");
    ctx.param("max_ground_z", c.max_ground_z, "Occupied voxels above this are never ground", "m");
    ctx.param("inflation_radius", c.inflation_radius, "Soft-cost band beyond the robot radius",
              "m");
    ctx.param("unknown_is_obstacle", c.unknown_is_obstacle, "Treat unobserved cells as obstacles");
    ctx.param("unknown_cost", c.unknown_cost, "Extra cost of unobserved cells");
    GoalNavigatorConfig nav;
    ctx.param("goal_tolerance", nav.goal_tolerance, "REACHED within this distance", "m");
    ctx.param("replan_period", nav.replan_period,
              "Replan at most this often on map changes (always when blocked)", "s");
    ctx.param("plan_rate", plan_rate_, "Planning loop rate", "Hz", Range::positive(50.0));
    ctx.param("max_cells", c.max_cells,
              "Largest costmap grid built from a map (larger maps are refused, reported)", "cells",
              Range::closed(1e4, 1e8));
    ctx.param("goal", initial_goal_, "Optional initial goal [x, y] (else wait for the goal topic)",
              "m");
    if (!initial_goal_.empty() && initial_goal_.size() != 2)
      ctx.fail_param("goal", "must be [x, y]");
    nav_ = GoalNavigator(nav);
    if (initial_goal_.size() == 2) set_goal({initial_goal_[0], initial_goal_[1]});
    plan_pub_ = ctx.publish<nav_msgs::msg::Path>("plan", Qos::latched());
    ctx.subscribe<geometry_msgs::msg::PoseStamped>(
        "goal", [this](const std::shared_ptr<const geometry_msgs::msg::PoseStamped>& m) {
          set_goal({m->pose().position().x(), m->pose().position().y()});
        });
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odom", [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& m) {
          const double x = m->pose().pose().position().x(), y = m->pose().pose().position().y();
          if (std::isfinite(x) && std::isfinite(y)) nav_.set_pose({x, y});
        });
    ctx.subscribe<peral::msg::Octomap>(
        "map/octomap", [this](const std::shared_ptr<const peral::msg::Octomap>& m) { on_map(*m); },
        Qos::latched());
    ctx.timer(1.0 / plan_rate_, [this] { tick_goal(); });
  }

  void set_goal(Point2 g) {
    if (!nav_.set_goal(g))
      publish_status(S::UNREACHABLE, "goal has non-finite coordinates", {0, 0});
  }

  void on_map(const peral::msg::Octomap& m) {
    std::string err;
    auto tree = CostmapBuilder::parse(m.data(), m.resolution(), &err);
    if (!tree) {
      ctx_->report(DiagLevel::Warn, "map/octomap ignored: " + err);
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    CostmapStats st;
    Costmap built = CostmapBuilder::build(*tree, cost_cfg_, &st);
    if (!st.rejected.empty()) {  // keep planning on the previous costmap
      ctx_->report(DiagLevel::Warn, "map/octomap ignored: " + st.rejected);
      return;
    }
    nav_.set_costmap(std::move(built));
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    stats_ = st;
  }

  void tick_goal() {
    const Time now = ctx_->now();
    const GoalStep s = nav_.step(now.sec());
    if (s.publish_path) publish_path(s.path, now);
    publish_status(to_msg(s.state), s.text, nav_.has_goal() ? nav_.goal() : Point2{});
    if (!s.planned) return;
    // One report per plan: a failed plan is a warning until the next plan succeeds.
    ctx_->report(s.failed ? DiagLevel::Warn : DiagLevel::Ok, s.text,
                 {{"plans", static_cast<double>(nav_.plans())},
                  {"expanded", static_cast<double>(s.plan.expanded)},
                  {"costmap_build_ms", build_ms_},
                  {"lethal_cells", static_cast<double>(stats_.lethal)},
                  {"slope_cells", static_cast<double>(stats_.slope)},
                  {"unknown_cells", static_cast<double>(stats_.unknown)}});
  }

  static std::uint8_t to_msg(GoalState st) {
    switch (st) {
      case GoalState::Idle:
        return S::IDLE;
      case GoalState::Planning:
        return S::PLANNING;
      case GoalState::Following:
        return S::FOLLOWING;
      case GoalState::Reached:
        return S::REACHED;
      case GoalState::Unreachable:
        return S::UNREACHABLE;
      case GoalState::OutsideMap:
        return S::OUTSIDE_MAP;
    }
    return S::IDLE;
  }

  void publish_path(const std::vector<Point2>& pts, Time now) {
    nav_msgs::msg::Path p;
    p.header(make_header(now, "world"));
    std::vector<geometry_msgs::msg::PoseStamped> poses;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Point2 a = pts[k], b = pts[std::min(pts.size() - 1, k + 1)];
      const Point2 c = k + 1 < pts.size() ? a : pts[k > 0 ? k - 1 : 0];
      const double yaw =
          k + 1 < pts.size() ? std::atan2(b.y - a.y, b.x - a.x) : std::atan2(a.y - c.y, a.x - c.x);
      geometry_msgs::msg::PoseStamped ps;
      ps.header(p.header());
      ps.pose().position().x(a.x);
      ps.pose().position().y(a.y);
      ps.pose().orientation().z(std::sin(0.5 * yaw));
      ps.pose().orientation().w(std::cos(0.5 * yaw));
      poses.push_back(ps);
    }
    p.poses(std::move(poses));
    plan_pub_.publish(std::move(p));
  }

  void publish_status(std::uint8_t state, const std::string& text, Point2 goal) {
    const bool changed = state != last_state_ || text != last_text_;
    last_state_ = state;
    last_text_ = text;
    const Time now = ctx_->now();
    if (!changed && (now - last_status_).sec() < 1.0) return;
    last_status_ = now;
    if (changed) ctx_->log().info("status {}: {}", state, text);
    peral::msg::PlannerStatus s;
    s.header(make_header(now, "world"));
    s.state(state);
    s.text(text);
    s.goal().x(goal.x);
    s.goal().y(goal.y);
    status_pub_.publish(std::move(s));
  }

  Context* ctx_{nullptr};
  std::string mode_{"trajectory"};
  Publisher<peral::msg::PlannerStatus> status_pub_;
  // trajectory
  TrajectoryConfig traj_cfg_;
  TrajectoryResult traj_;
  Publisher<peral::msg::Reference> ref_pub_;
  double start_delay_{1.0}, finish_margin_{1.0};
  bool shutdown_when_done_{false}, published_{false}, shutdown_sent_{false},
      origin_from_odom_{false}, has_odom_{false};
  std::array<double, 3> first_odom_{};
  Time start_{};
  // goal
  CostmapConfig cost_cfg_;
  GoalNavigator nav_;
  CostmapStats stats_;
  Publisher<nav_msgs::msg::Path> plan_pub_;
  std::vector<double> initial_goal_;
  double plan_rate_{2.0}, build_ms_{0.0};
  Time last_status_{-1000000000000};
  std::uint8_t last_state_{255};
  std::string last_text_;
};

}  // namespace peral::planner

PERAL_REGISTER_COMPONENT(
    peral::planner::PlannerComponent, "planner",
    "Reference trajectories (figure-8, circle, oval, file) and A* goal planning on the OctoMap")
