// listener: records the Blob sequence numbers it receives; writes them to a file in stop(),
// which is how tests see that shutdown ran stop() and that nothing was duplicated.
#include <string>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/util/atomic_file.hpp"

namespace peral::examples {

class ListenerComponent : public Component {
 public:
  struct Config {
    std::string topic{"chatter"};
    std::string out;  ///< file written on stop: one "<recv_time_ns> <seq>" line per sample
    bool latched{false};
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("topic", cfg_.topic, "Topic to listen to");
    ctx.param("out", cfg_.out,
              "File written on stop (one line per sample: receive time [ns], seq)");
    ctx.param("latched", cfg_.latched, "Subscribe with latched QoS");
    ctx.subscribe<peral::msg::Blob>(
        cfg_.topic,
        [this](const std::shared_ptr<const peral::msg::Blob>& m) {
          got_.emplace_back(ctx_->now().ns, m->seq());
        },
        cfg_.latched ? Qos::latched() : Qos::state());
  }

  void stop() override {
    ctx_->log().info("received {} samples", got_.size());
    if (cfg_.out.empty()) return;
    std::string text;
    for (auto& [t, s] : got_) text += std::to_string(t) + " " + std::to_string(s) + "\n";
    std::string why;  // atomic: readers never see a half file
    if (!util::write_file_atomic(cfg_.out, text, &why)) ctx_->log().error("listener: {}", why);
  }

 private:
  Context* ctx_{nullptr};
  Config cfg_;
  std::vector<std::pair<std::int64_t, std::uint64_t>> got_;
};

}  // namespace peral::examples

PERAL_REGISTER_COMPONENT(peral::examples::ListenerComponent, "listener",
                         "Example: records received Blob sequence numbers to a file on stop")
