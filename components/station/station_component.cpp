// station: the ground station. Follows a robot over DDS and (1) logs map completeness, confirmed
// ground targets and component failures as lines, for headless use; (2) keeps the latest
// map/octomap on disk (atomically), so the map survives the link or the robot going away;
// (3) serves the operator's browser view (map by height, pose and trail, reference and plan,
// excitation, targets, completeness over time, health and topic rates, staleness) with live
// updates over server-sent events; (4) with `teleop: true`, forwards the page's drive commands
// to cmd/manual (the controller's override timeout applies).
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include <octomap/OcTree.h>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/station/http_server.hpp"
#include "peral/station/station_state.hpp"
#include "peral/station/web_assets.hpp"
#include "peral/util/atomic_file.hpp"
#include "peral/util/octree_bytes.hpp"

namespace peral::station {

namespace {
double stamp_sec(const builtin_interfaces::msg::Time& t) {
  return t.sec() + 1e-9 * t.nanosec();
}
double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
}
template <class T>
bool retracted(const T& t) {
  if constexpr (requires { t.retracted(); })
    return t.retracted();
  else
    return false;
}
}  // namespace

class StationComponent : public Component {
 public:
  struct Config {
    std::string map_out{
        "station_map.bt"};    ///< latest map/octomap as an OctoMap .bt file ("" = don't write)
    double stats_every{5.0};  ///< [s] period of the map/stats log line
    int http_port{-1};        ///< browser view port (-1 = no web server, 0 = any free port)
    std::string http_bind{"127.0.0.1"};  ///< address the page is served on
    double update_period{0.25};          ///< [s] live-update period of the page
    double stale_after{3.0};             ///< [s] silence after which a topic is shown stale
    bool teleop{false};                  ///< accept drive commands from the page
    double teleop_max_v{0.5};            ///< [m/s]
    double teleop_max_w{1.5};            ///< [rad/s]
    double teleop_hold{0.3};             ///< [s] a page command is repeated this long, then zero
    std::string http_token;  ///< when set, the page needs it (peral station sets one with --secure)
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("map_out", cfg_.map_out,
              "Where to write the latest map/octomap (.bt); empty: don't write");
    ctx.param("stats_every", cfg_.stats_every, "Period of the map/stats log line", "s");
    ctx.param("http_port", cfg_.http_port,
              "Browser view port (-1: no web server, 0: any free port)");
    ctx.param("http_bind", cfg_.http_bind, "IPv4 address the browser view listens on");
    ctx.param("update_period", cfg_.update_period, "Live-update period of the page", "s");
    ctx.param("stale_after", cfg_.stale_after, "Silence after which a topic is shown stale", "s");
    ctx.param("teleop", cfg_.teleop, "Accept drive commands from the page (publishes cmd/manual)");
    ctx.param("teleop_max_v", cfg_.teleop_max_v, "Largest page speed command", "m/s");
    ctx.param("teleop_max_w", cfg_.teleop_max_w, "Largest page turn-rate command", "rad/s");
    ctx.param("teleop_hold", cfg_.teleop_hold, "A page command is repeated this long, then stops",
              "s");
    ctx.param("http_token", cfg_.http_token,
              "Credential the page requires (?token=, cookie or Bearer); empty: none");
    state_ = StationState({cfg_.stale_after});
    state_.set_info("teleop", cfg_.teleop ? "on" : "off");

    ctx.subscribe<peral::msg::MapStats>(
        "map/stats", [this](const std::shared_ptr<const peral::msg::MapStats>& m) {
          seen("map/stats");
          stats_ = m;
          state_.on_stats(m->completeness(), m->completeness_near_ground(), m->occupied_voxels(),
                          m->reference_voxels(), stamp_sec(m->header().stamp()));
        });
    ctx.subscribe<peral::msg::GroundTargets>(
        "targets", [this](const std::shared_ptr<const peral::msg::GroundTargets>& m) {
          seen("targets");
          std::vector<TargetView> v;
          for (auto& t : m->targets()) {
            v.push_back({t.id(), t.position().x(), t.position().y(), t.position().z(),
                         t.extent().x(), t.extent().y(), t.extent().z(), t.yaw(), t.confidence(),
                         stamp_sec(t.first_seen()), t.confirmed(), retracted(t)});
            if (t.confirmed() && announced_.insert(t.id()).second)
              ctx_->log().warn(
                  "GROUND TARGET {} confirmed at ({:.2f}, {:.2f}) m, confidence {:.2f}", t.id(),
                  t.position().x(), t.position().y(), t.confidence());
          }
          state_.on_targets(v, wall());
        });
    ctx.subscribe<peral::msg::Diagnostics>(
        "diagnostics",
        [this](const std::shared_ptr<const peral::msg::Diagnostics>& d) {
          seen("diagnostics");
          state_.on_diagnostics(d->component(), d->level(), d->text(), wall());
          if (d->level() >= 2)
            ctx_->log().error("robot component {}: {}", d->component(), d->text());
        },
        Qos::state(50));
    ctx.subscribe<peral::msg::Octomap>(
        "map/octomap",
        [this](const std::shared_ptr<const peral::msg::Octomap>& m) {
          seen("map/octomap", true);
          // Bytes from another participant: OctoMap's reader trusts them (garbage crashes it), so
          // the structure is checked first and a bad sample is logged and dropped.
          const auto check = util::check_octree_binary_data(m->data().data(), m->data().size());
          if (!util::octree_resolution_ok(m->resolution()) || !check.ok) {
            ++maps_rejected_;
            ctx_->log().warn("map/octomap rejected ({} so far): {}", maps_rejected_,
                             check.ok ? "resolution " + std::to_string(m->resolution()) +
                                            " m outside [1e-4, 1e3]"
                                      : check.why);
            return;
          }
          save(*m);
          if (server_)
            state_.on_map(
                top_down_from_binary(m->data().data(), m->data().size(), m->resolution()));
        },
        Qos::latched());
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odom",
        [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& m) {
          seen("odom");
          auto& p = m->pose().pose();
          state_.on_odom(
              {p.position().x(), p.position().y(), p.position().z(), yaw_of(p.orientation())},
              stamp_sec(m->header().stamp()), wall());
        },
        Qos::sensor(20));  // best effort: matches the robot's writer whatever its reliability
    ctx.subscribe<peral::msg::Reference>(
        "reference",
        [this](const std::shared_ptr<const peral::msg::Reference>& m) {
          seen("reference", true);
          std::vector<std::pair<double, double>> xy;
          for (auto& s : m->samples()) xy.emplace_back(s.x(), s.y());
          state_.on_reference(xy, m->name());
        },
        Qos::latched());
    ctx.subscribe<nav_msgs::msg::Path>(
        "plan",
        [this](const std::shared_ptr<const nav_msgs::msg::Path>& m) {
          seen("plan", true);
          std::vector<std::pair<double, double>> xy;
          for (auto& p : m->poses())
            xy.emplace_back(p.pose().position().x(), p.pose().position().y());
          state_.on_plan(xy);
        },
        Qos::latched());
    ctx.subscribe<peral::msg::ExcitationState>(
        "controller/excitation",
        [this](const std::shared_ptr<const peral::msg::ExcitationState>& m) {
          seen("controller/excitation");
          state_.on_excitation(
              {m->mode(), m->amplitude(), m->added_v(), m->added_w(), m->predicted_pitch()});
        },
        Qos::sensor(20));
    ctx.subscribe<peral::msg::PlannerStatus>(
        "planner/status", [this](const std::shared_ptr<const peral::msg::PlannerStatus>&) {
          seen("planner/status");
        });
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        "cloud/preview",
        [this](const std::shared_ptr<const sensor_msgs::msg::PointCloud2>&) {
          seen("cloud/preview");
        },
        Qos::sensor(2));
    if (cfg_.teleop) {
      teleop_pub_ = ctx.publish<geometry_msgs::msg::Twist>("cmd/manual", Qos::state());
      ctx.timer(0.05, [this] { teleop_tick(); });
    }
    ctx.timer(cfg_.stats_every, [this] { log_stats(); });
    if (cfg_.http_port >= 0) ctx.timer(cfg_.update_period, [this] { push(); });
  }

  void start() override {
    t0_ = std::chrono::steady_clock::now();
    if (cfg_.http_port < 0 || ctx_->dry_run()) return;
    HttpServerOptions o;
    o.bind = cfg_.http_bind;
    o.port = cfg_.http_port;
    o.token = cfg_.http_token;
    server_ = std::make_unique<HttpServer>();
    std::string err;
    if (!server_->start(
            o, [this](const HttpRequest& r) { return handle(r); }, &err)) {
      server_.reset();
      throw std::runtime_error("station web server: " + err);
    }
    ctx_->log().info("station view on http://{}:{}/{} (teleop {})", cfg_.http_bind, server_->port(),
                     cfg_.http_token.empty() ? "" : "?token=" + cfg_.http_token,
                     cfg_.teleop ? "on" : "off");
  }

  void stop() override {
    if (server_) server_->stop();
    log_stats();
  }

 private:
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  void seen(const std::string& topic, bool latched = false) {
    state_.on_topic(topic, wall(), latched);
  }

  // Runs on the component's executor: render state, hand strings to the server thread.
  void push() {
    if (!server_) return;
    std::string s = state_.state_json(wall());
    if (state_.map_version() != pushed_map_) {
      pushed_map_ = state_.map_version();
      std::string m = state_.map_json();
      server_->broadcast("map", m, true);
      std::lock_guard lk(mu_);
      map_json_ = std::move(m);
    }
    server_->broadcast("state", s, true);
    std::lock_guard lk(mu_);
    state_json_ = std::move(s);
  }

  // Runs on the server thread: only touches mu_-guarded strings and the teleop slot.
  HttpResponse handle(const HttpRequest& r) {
    if (r.method != "GET" && r.method != "POST")
      return {405, "text/plain; charset=utf-8", "method not allowed\n", {{"Allow", "GET, POST"}}};
    if (r.method == "GET") {
      if (r.path == "/api/state" || r.path == "/api/map") {
        std::lock_guard lk(mu_);
        const std::string& body = r.path == "/api/state" ? state_json_ : map_json_;
        return {200, "application/json", body.empty() ? "null" : body, {}};
      }
      const WebAsset* a = find_web_asset(r.path == "/" ? "/index.html" : r.path);
      if (a) return {200, std::string(a->content_type), std::string(a->body), {}};
      return {404, "text/plain; charset=utf-8", "not found\n", {}};
    }
    if (r.path != "/api/teleop") return {404, "text/plain; charset=utf-8", "not found\n", {}};
    if (!cfg_.teleop)
      return {403,
              "text/plain; charset=utf-8",
              "teleop is off (start the station with --teleop)\n",
              {}};
    std::map<std::string, std::string> q = r.query;
    if (!r.body.empty() && !parse_query(r.body, q))
      return {400, "text/plain; charset=utf-8", "bad form body\n", {}};
    double v = 0, w = 0;
    if (!q.count("v") || !q.count("w") ||
        !parse_bounded_double(q["v"], -cfg_.teleop_max_v, cfg_.teleop_max_v, v) ||
        !parse_bounded_double(q["w"], -cfg_.teleop_max_w, cfg_.teleop_max_w, w))
      return {400,
              "text/plain; charset=utf-8",
              "need v in [-" + std::to_string(cfg_.teleop_max_v) + ", " +
                  std::to_string(cfg_.teleop_max_v) + "] m/s and w in [-" +
                  std::to_string(cfg_.teleop_max_w) + ", " + std::to_string(cfg_.teleop_max_w) +
                  "] rad/s\n",
              {}};
    std::lock_guard lk(mu_);
    teleop_v_ = v;
    teleop_w_ = w;
    teleop_at_ = wall();
    ++teleop_commands_;
    return {204, "text/plain; charset=utf-8", "", {}};
  }

  // Repeat the page's last command while it is fresh; one zero command when it goes stale.
  void teleop_tick() {
    double v, w, at;
    {
      std::lock_guard lk(mu_);
      v = teleop_v_;
      w = teleop_w_;
      at = teleop_at_;
    }
    bool fresh = at > 0 && wall() - at < cfg_.teleop_hold;
    if (!fresh && !teleop_active_) return;
    teleop_active_ = fresh;
    geometry_msgs::msg::Twist t;
    t.linear().x(fresh ? v : 0);
    t.angular().z(fresh ? w : 0);
    teleop_pub_.publish(std::move(t));
  }

  void log_stats() {
    if (!stats_) {
      ctx_->log().info("no map/stats received yet");
      return;
    }
    std::string c =
        stats_->completeness() < 0
            ? std::string("no reference")
            : fmt::format("completeness {:.1f}% (near ground {:.1f}%)",
                          100 * stats_->completeness(), 100 * stats_->completeness_near_ground());
    ctx_->log().info("map: {} occupied voxels at {:.2f} m, {}, {} maps saved",
                     stats_->occupied_voxels(), stats_->resolution(), c, maps_saved_);
  }

  // map/octomap carries OcTree::writeBinaryData bytes; rebuild the tree to write a proper .bt
  // (its header holds the node count), atomically: a reader never sees half a map.
  void save(const peral::msg::Octomap& m) {
    if (cfg_.map_out.empty()) return;
    octomap::OcTree tree(m.resolution());
    std::istringstream in(
        std::string(reinterpret_cast<const char*>(m.data().data()), m.data().size()));
    tree.readBinaryData(in);
    std::string why;
    if (!util::write_atomically(
            cfg_.map_out, [&](std::ostream& out) { return tree.writeBinary(out); }, &why)) {
      ctx_->log().error("cannot write {}: {}", cfg_.map_out, why);
      return;
    }
    ++maps_saved_;
  }

  Context* ctx_{nullptr};
  Config cfg_;
  StationState state_;
  std::shared_ptr<const peral::msg::MapStats> stats_;
  std::size_t maps_saved_{0}, maps_rejected_{0};
  std::set<std::uint32_t> announced_;
  std::chrono::steady_clock::time_point t0_{std::chrono::steady_clock::now()};
  std::unique_ptr<HttpServer> server_;
  std::uint64_t pushed_map_{0};
  Publisher<geometry_msgs::msg::Twist> teleop_pub_;
  bool teleop_active_{false};
  std::mutex mu_;  // below: shared with the server thread
  std::string state_json_, map_json_;
  double teleop_v_{0}, teleop_w_{0}, teleop_at_{0};
  std::uint64_t teleop_commands_{0};
};

}  // namespace peral::station

PERAL_REGISTER_COMPONENT(
    peral::station::StationComponent, "station",
    "Ground station: browser view (--http_port), log lines, latest map on disk, optional teleop")
