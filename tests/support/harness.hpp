#pragma once
// Component-level test harness: loads real component plugins into a lockstep sim-clock host
// (DDS off, so parallel tests never hear each other), injects messages, records outputs.
//
//   peral::testing::Harness h;
//   h.add("controller", "ctl", "rate: 100\nexcitation: off");
//   auto& wheels = h.record<peral::msg::WheelCommand>("drive/wheels");
//   h.start();
//   h.inject("odom", odom_msg);
//   h.run_for(1.0);
//   EXPECT_FALSE(wheels.empty());
#include <memory>
#include <string>
#include <vector>

#include "peral/msgs.hpp"
#include "peral/qos.hpp"
#include "peral/time.hpp"

namespace peral::host {
class Host;
}

namespace peral::testing {

template <class T>
struct Recorded {
  Time at;  ///< host time of delivery
  std::shared_ptr<const T> msg;
};

template <class T>
using Recorder = std::vector<Recorded<T>>;

struct HarnessOptions {
  std::uint64_t seed{1};
  std::vector<std::string> plugin_path{
      PERAL_PLUGIN_DIR};  ///< plugin directories, searched in order
  bool dds{false};        ///< also bridge to Fast DDS (then give a unique domain id)
  int domain_id{0};
};

class Harness {
 public:
  static constexpr int kRecordDepth = 10000;  ///< the host's largest subscription depth

  explicit Harness(HarnessOptions opts = {});
  ~Harness();
  Harness(const Harness&) = delete;
  Harness& operator=(const Harness&) = delete;

  /// Load component `type` as `name`; `params_yaml` is a YAML map (text). Configures it now
  /// (throws peral::ConfigError / std::runtime_error on bad params). `remaps_yaml`: map from->to.
  void add(const std::string& type, const std::string& name, const std::string& params_yaml = "{}",
           const std::string& remaps_yaml = "{}");
  /// Start all components (config order).
  void start();
  /// Publish `msg` on `topic` as if from another component.
  template <class T>
  void inject(const std::string& topic, T msg, Qos qos = Qos::state()) {
    inject_erased(topic, type_ops<T>(), qos, std::make_shared<const T>(std::move(msg)));
  }
  /// Record every message on `topic` (call before start()); the reference stays valid. The
  /// recorder's queue is as deep as the host allows, so it sees every sample of a burst.
  template <class T>
  Recorder<T>& record(const std::string& topic, Qos qos = Qos::state()) {
    qos.depth = kRecordDepth;
    auto rec = std::make_shared<Recorder<T>>();
    subscribe_erased(topic, type_ops<T>(), qos, [this, rec](const std::shared_ptr<const void>& m) {
      rec->push_back({now(), std::static_pointer_cast<const T>(m)});
    });
    keep_.push_back(rec);
    return *rec;
  }
  /// Advance simulated time by `seconds`, delivering everything in lockstep.
  void run_for(double seconds);
  /// Deliver all pending messages without advancing time.
  void spin();
  Time now() const;
  /// True when the component threw from a callback and was marked failed.
  bool failed(const std::string& name) const;
  /// Stop all components (reverse order); also done by the destructor.
  void stop();
  host::Host& host();

 private:
  void inject_erased(const std::string& topic, const TypeOps& ops, Qos qos,
                     std::shared_ptr<const void> msg);
  void subscribe_erased(const std::string& topic, const TypeOps& ops, Qos qos,
                        std::function<void(const std::shared_ptr<const void>&)> cb);
  std::unique_ptr<host::Host> host_;
  std::vector<std::shared_ptr<void>> keep_;
};

}  // namespace peral::testing
