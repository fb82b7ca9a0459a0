// listener: records the Blob sequence numbers it receives; writes them to a file in stop(),
// which is how tests see that shutdown ran stop() and that nothing was duplicated.
#include <filesystem>
#include <fstream>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"

namespace peral::examples {

class Listener : public Component {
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
    auto tmp = cfg_.out + ".tmp";
    {
      std::ofstream f(tmp);
      for (auto& [t, s] : got_) f << t << " " << s << "\n";
    }
    std::filesystem::rename(tmp, cfg_.out);  // atomic: readers never see a half file
  }

 private:
  Context* ctx_{nullptr};
  Config cfg_;
  std::vector<std::pair<std::int64_t, std::uint64_t>> got_;
};

}  // namespace peral::examples

PERAL_REGISTER_COMPONENT(peral::examples::Listener, "listener",
                         "Records received Blob sequence numbers to a file on stop")
