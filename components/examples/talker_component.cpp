// talker: publishes peral::msg::Blob samples with a sequence number at a fixed rate.
#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"

namespace peral::examples {

class TalkerComponent : public Component {
 public:
  struct Config {
    double rate{10.0};  ///< [Hz]
    int size{64};       ///< payload [bytes]
    std::string topic{"chatter"};
    bool latched{false};  ///< publish with latched QoS (late joiners get the last sample)
    int count{0};         ///< stop publishing after this many (0: unlimited)
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    // A rate of 1e12 Hz would never let a lockstep host advance, 1e-12 Hz overflows the clock.
    ctx.param("rate", cfg_.rate, "Publish rate", "Hz", Range::closed(1e-3, 1e4));
    ctx.param("size", cfg_.size, "Payload size", "bytes", Range::closed(0, 64 << 20));
    ctx.param("topic", cfg_.topic, "Topic to publish on");
    ctx.param("latched", cfg_.latched, "Use latched QoS");
    ctx.param("count", cfg_.count, "Samples to publish (0: unlimited)", "", Range::at_least(0));
    pub_ = ctx.publish<peral::msg::Blob>(cfg_.topic, cfg_.latched ? Qos::latched() : Qos::state());
    ctx.timer(1.0 / cfg_.rate, [this] { tick(); });
  }

 private:
  void tick() {
    if (cfg_.count > 0 && seq_ >= static_cast<std::uint64_t>(cfg_.count)) return;
    peral::msg::Blob b;
    b.header(make_header(ctx_->now(), ctx_->name()));
    b.seq(seq_++);
    b.data(std::vector<std::uint8_t>(static_cast<std::size_t>(cfg_.size),
                                     static_cast<std::uint8_t>(seq_)));
    pub_.publish(std::move(b));
    // Once, so that tests can wait for "all published" instead of sleeping.
    if (cfg_.count > 0 && seq_ == static_cast<std::uint64_t>(cfg_.count))
      ctx_->log().info("published all {} samples", cfg_.count);
  }

  Context* ctx_{nullptr};
  Config cfg_;
  Publisher<peral::msg::Blob> pub_;
  std::uint64_t seq_{0};
};

}  // namespace peral::examples

PERAL_REGISTER_COMPONENT(peral::examples::TalkerComponent, "talker",
                         "Example: publishes Blob samples with a sequence number at a rate")
