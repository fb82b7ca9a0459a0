// exp_fake_robot: a stand-in for the whole stack in runner tests. It publishes what the
// metrics component listens to — truth on a circle with seeded noise, odometry with an offset,
// a circular reference, map stats, a target detection — and can fail on purpose.
#include <cmath>
#include <random>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"

namespace peral {

class FakeRobotComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("radius", radius_, "Circle radius", "m");
    ctx.param("lag", lag_, "Robot lags the reference by this angle", "rad");
    ctx.param("noise", noise_, "Seeded position noise (std)", "m");
    ctx.param("odom_offset", odom_offset_, "Constant odometry x offset", "m");
    ctx.param("power", power_, "Motor power", "W");
    ctx.param("completeness_rate", rate_, "Completeness gained per second", "1/s");
    ctx.param("fail_at", fail_at_, "Throw from a callback at this time (<0: never)", "s");
    ctx.param("abort_at", abort_at_, "Abort the process at this time (<0: never)", "s");
    ctx.param("slow", slow_us_, "Busy-wait per 10 ms tick (slow runs for interrupt tests)", "us");
    ctx.param("false_alarm", false_alarm_,
              "Confirm a track far from the target at 1 s, retract it at 1.5 s");
    truth_ = ctx.publish<msg::GroundTruth>("sim/ground_truth", Qos::state(200));
    odom_ = ctx.publish<nav_msgs::msg::Odometry>("odom", Qos::state(100));
    ref_ = ctx.publish<msg::Reference>("reference", Qos::latched());
    stats_ = ctx.publish<msg::MapStats>("map/stats", Qos::state());
    targets_ = ctx.publish<msg::GroundTargets>("targets", Qos::state());
    rng_.seed(ctx.seed());
    ctx.timer(0.01, [this] { tick(); });
  }

  void start() override {
    msg::Reference r;
    r.header(make_header(ctx_->now(), "world"));
    r.name("circle");
    for (int i = 0; i <= 1000; ++i) {
      msg::ReferenceSample s;
      s.t(i * 0.1);
      s.x(std::cos(s.t()));
      s.y(std::sin(s.t()));
      r.samples().push_back(s);
    }
    ref_.publish(std::move(r));
  }

 private:
  void tick() {
    const double t = ctx_->now().sec();
    if (fail_at_ >= 0 && t >= fail_at_) throw std::runtime_error("fake failure on purpose");
    if (abort_at_ >= 0 && t >= abort_at_) std::abort();
    if (slow_us_ > 0) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(slow_us_);
      while (std::chrono::steady_clock::now() < until) {}
    }
    std::normal_distribution<double> n(0.0, noise_);
    const double a = t - lag_;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() =
        Eigen::Vector3d(radius_ * std::cos(a) + n(rng_), radius_ * std::sin(a) + n(rng_), 0.125);
    msg::GroundTruth g;
    g.header(make_header(ctx_->now(), "world"));
    g.robot(to_msg(T));
    g.lidar(to_msg(T));
    g.unit_pitch(0.1 * std::sin(3 * t));
    g.motor_power(power_);
    truth_.publish(std::move(g));
    if (++ticks_ % 10 == 0) {
      nav_msgs::msg::Odometry o;
      o.header(make_header(ctx_->now(), "world"));
      Eigen::Isometry3d E = T;
      E.translation().x() += odom_offset_;
      o.pose().pose(to_msg(E));
      odom_.publish(std::move(o));
    }
    if (ticks_ % 100 == 0) {
      msg::MapStats s;
      s.header(make_header(ctx_->now(), "world"));
      s.completeness(std::min(1.0, rate_ * t));
      s.completeness_near_ground(std::min(1.0, 0.5 * rate_ * t));
      stats_.publish(std::move(s));
      msg::GroundTargets gt;
      gt.header(make_header(ctx_->now(), "world"));
      if (t >= 2.0) {
        msg::GroundTarget tg;
        tg.id(1);
        tg.position().x(2.1);
        tg.position().y(0.0);
        tg.confirmed(true);
        gt.targets().push_back(tg);
      }
      if (false_alarm_ && t >= 1.0 &&
          t < 1.5) {  // confirmed 5 m away, then retracted: still counts
        msg::GroundTarget tg;
        tg.id(2);
        tg.position().x(-3.0);
        tg.position().y(0.0);
        tg.confirmed(true);
        gt.targets().push_back(tg);
      }
      targets_.publish(std::move(gt));
    }
  }

  Context* ctx_{nullptr};
  double radius_{1.0}, lag_{0.0}, noise_{0.0}, odom_offset_{0.0}, power_{5.0}, rate_{0.1};
  double fail_at_{-1.0}, abort_at_{-1.0};
  int slow_us_{0};
  bool false_alarm_{false};
  std::uint64_t ticks_{0};
  std::mt19937_64 rng_;
  Publisher<msg::GroundTruth> truth_;
  Publisher<nav_msgs::msg::Odometry> odom_;
  Publisher<msg::Reference> ref_;
  Publisher<msg::MapStats> stats_;
  Publisher<msg::GroundTargets> targets_;
};

}  // namespace peral

PERAL_REGISTER_COMPONENT(peral::FakeRobotComponent, "exp_fake_robot",
                         "Test stand-in publishing truth/odom/reference/map stats")
