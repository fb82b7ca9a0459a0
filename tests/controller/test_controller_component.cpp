// The controller plugin in the lockstep harness: watchdog, manual override, failed upstream,
// params.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>

#include "harness.hpp"
#include "peral/convert.hpp"

using peral::Time;
using peral::testing::Harness;
namespace WM = peral::msg::WheelCommand_Constants;

namespace {

peral::msg::Reference circle_reference(double start_s) {
  peral::msg::Reference r;
  r.header(peral::make_header(Time::from_sec(start_s), "world"));
  r.name("circle");
  for (int k = 0; k <= 1500; ++k) {
    const double t = 0.02 * k, a = 0.5 * t;
    peral::msg::ReferenceSample s;
    s.t(t), s.x(std::sin(a)), s.y(1.0 - std::cos(a)), s.yaw(std::remainder(a, 2 * M_PI)), s.v(0.5),
        s.w(0.5);
    r.samples().push_back(s);
  }
  return r;
}

nav_msgs::msg::Odometry odom_at(Time t, double x, double y, double yaw) {
  nav_msgs::msg::Odometry o;
  o.header(peral::make_header(t, "world"));
  o.pose().pose().position().x(x);
  o.pose().pose().position().y(y);
  o.pose().pose().orientation().z(std::sin(yaw / 2));
  o.pose().pose().orientation().w(std::cos(yaw / 2));
  o.pose().covariance()[0] = o.pose().covariance()[7] = 1e-4;
  return o;
}

/// Drives a kinematic unicycle from the recorded wheel commands (r = 0.035, d = 0.12).
struct Plant {
  double x{0}, y{0}, yaw{0};
  void apply(const peral::msg::WheelCommand& w, double dt) {
    const double v = 0.035 * 0.5 * (w.left() + w.right()),
                 om = 0.035 * (w.right() - w.left()) / 0.12;
    x += v * dt * std::cos(yaw), y += v * dt * std::sin(yaw), yaw += om * dt;
  }
};

// The robot's own map: 5 cm floor voxels over a 12 x 12 m square, in 0.1 m blocks of which
// the share `coverage` is occupied (a deterministic pattern), as the mapping would publish it.
peral::msg::Octomap floor_map(double coverage) {
  octomap::OcTree t(0.05);
  for (int i = -60; i < 60; ++i)
    for (int j = -60; j < 60; ++j) {
      if (((i * 37 + j * 11) % 100 + 100) % 100 >= coverage * 100) continue;
      for (double dx : {0.025, 0.075})
        for (double dy : {0.025, 0.075}) t.updateNode(i * 0.1 + dx, j * 0.1 + dy, 0.025, true);
    }
  std::ostringstream os;
  t.writeBinaryData(os);
  const std::string bytes = os.str();
  peral::msg::Octomap m;
  m.resolution(0.05);
  m.data().assign(bytes.begin(), bytes.end());
  return m;
}

}  // namespace

TEST(ControllerComponent, WatchdogStopsWithinCycleOfStaleOdometry) {
  Harness h;
  h.add("controller", "controller", "{excitation: off}");
  auto& wheels = h.record<peral::msg::WheelCommand>("drive/wheels");
  h.start();
  h.inject("reference", circle_reference(0.2), peral::Qos::latched());
  Plant p;
  std::size_t seen = 0;
  double last_odom = 0;
  for (int i = 0; i < 200; ++i) {  // 2 s of fresh odometry
    last_odom = h.now().sec();
    h.inject("odom", odom_at(h.now(), p.x, p.y, p.yaw));
    h.run_for(0.01);
    for (; seen < wheels.size(); ++seen) p.apply(*wheels[seen].msg, 0.01);
  }
  ASSERT_FALSE(wheels.empty());
  EXPECT_EQ(wheels.back().msg->mode(), WM::MODE_TRAJECTORY);
  EXPECT_GT(std::abs(wheels.back().msg->left()) + std::abs(wheels.back().msg->right()), 1.0);
  h.run_for(1.0);  // odometry goes silent
  double stop_at = -1;
  for (const auto& w : wheels) {
    if (w.at.sec() <= last_odom) continue;
    if (stop_at < 0 && w.msg->mode() == WM::MODE_STOP) stop_at = w.at.sec();
    if (stop_at >= 0) {
      ASSERT_EQ(w.msg->left(), 0.0);
      ASSERT_EQ(w.msg->right(), 0.0);
    }
  }
  ASSERT_GT(stop_at, 0);
  EXPECT_LE(stop_at - last_odom, 0.3 + 0.011);
  EXPECT_GT(stop_at - last_odom, 0.3 - 1e-6);
}

TEST(ControllerComponent, ManualOverrideTakesOverAndTimesOutBack) {
  Harness h;
  h.add("controller", "controller", "{excitation: off, manual_timeout: 0.5}");
  auto& wheels = h.record<peral::msg::WheelCommand>("drive/wheels");
  h.start();
  h.inject("reference", circle_reference(0.0), peral::Qos::latched());
  geometry_msgs::msg::Twist manual;
  manual.linear().x(-0.1);
  manual.angular().z(0.5);
  for (int i = 0; i < 400; ++i) {
    const double t = h.now().sec();
    h.inject("odom", odom_at(h.now(), 0, 0, 0));
    if (t >= 1.0 && t < 2.0) h.inject("cmd/manual", manual);
    h.run_for(0.01);
  }
  int manual_n = 0, back = 0;
  for (const auto& w : wheels) {
    const double t = w.at.sec();
    if (t > 1.05 && t < 2.45) {
      ASSERT_EQ(w.msg->mode(), WM::MODE_MANUAL) << t;
      ++manual_n;
      if (t > 1.5) {
        EXPECT_NEAR(0.035 * 0.5 * (w.msg->left() + w.msg->right()), -0.1, 1e-9);
        EXPECT_NEAR(0.035 * (w.msg->right() - w.msg->left()) / 0.12, 0.5, 1e-9);
      }
    }
    if (t > 2.6) {
      ASSERT_EQ(w.msg->mode(), WM::MODE_TRAJECTORY) << t;
      ++back;
    }
  }
  EXPECT_GT(manual_n, 130);
  EXPECT_GT(back, 100);
}

TEST(ControllerComponent, FailedUpstreamStopsAndIsReported) {
  Harness h;
  h.add("controller", "controller", "{excitation: fixed, watch_components: [lidar_ingest]}");
  auto& wheels = h.record<peral::msg::WheelCommand>("drive/wheels");
  auto& diags = h.record<peral::msg::Diagnostics>("diagnostics", peral::Qos::state(100));
  h.start();
  h.inject("reference", circle_reference(0.0), peral::Qos::latched());
  for (int i = 0; i < 200; ++i) {
    if (i == 100) {
      peral::msg::Diagnostics d;
      d.component("lidar_ingest");
      d.level(peral::msg::Diagnostics_Constants::ERROR);
      d.text("failed");
      h.inject("diagnostics", d, peral::Qos::state(100));
    }
    h.inject("odom", odom_at(h.now(), 0, 0, 0));
    h.run_for(0.01);
  }
  bool stopped = false;
  for (const auto& w : wheels)
    if (w.at.sec() > 1.0 + 0.011) {
      ASSERT_EQ(w.msg->mode(), WM::MODE_STOP);
      ASSERT_EQ(w.msg->left(), 0.0);
      stopped = true;
    }
  EXPECT_TRUE(stopped);
  bool reported = false;
  for (const auto& d : diags)
    if (d.msg->component() == "controller" &&
        d.msg->text().find("lidar_ingest") != std::string::npos)
      reported = true;
  EXPECT_TRUE(reported);
}

TEST(ControllerComponent, BadParamsAreConfigErrors) {
  Harness h;
  EXPECT_THROW(h.add("controller", "c1", "{wheel_radius: -1}"), std::exception);
  EXPECT_THROW(h.add("controller", "c2", "{excitation: sometimes}"), std::exception);
  EXPECT_THROW(h.add("controller", "c3", "{band_low: 3.0, band_high: 1.0}"), std::exception);
}

TEST(ControllerComponent, AdaptiveExcitationFollowsNearGroundCoverage) {
  // Adaptive amplitude: full while the near-ground map is poor, zero once it is complete.
  Harness h;
  h.add("controller", "controller", "{excitation: adaptive}");
  auto& exc =
      h.record<peral::msg::ExcitationState>("controller/excitation", peral::Qos::sensor(20));
  auto& wheels = h.record<peral::msg::WheelCommand>("drive/wheels");
  h.start();
  h.inject("reference", circle_reference(0.0), peral::Qos::latched());
  Plant p;
  std::size_t seen = 0;
  auto drive = [&](double seconds, double coverage) {
    for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
      if (i % 100 == 0) h.inject("map/octomap", floor_map(coverage), peral::Qos::latched());
      h.inject("odom", odom_at(h.now(), p.x, p.y, p.yaw));
      h.run_for(0.01);
      for (; seen < wheels.size(); ++seen) p.apply(*wheels[seen].msg, 0.01);
    }
  };
  drive(4.0, 0.2);
  ASSERT_FALSE(exc.empty());
  const double low_cov = exc.back().msg->amplitude();
  EXPECT_EQ(exc.back().msg->mode(), 2);
  drive(2.0, 0.99);
  const double high_cov = exc.back().msg->amplitude();
  EXPECT_GT(low_cov, 0.02);
  EXPECT_LT(high_cov, 1e-9);
  for (const auto& e : exc) ASSERT_LE(std::abs(e.msg->added_v()), 0.08 + 1e-12);
}
