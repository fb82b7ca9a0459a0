// relay: republishes every Blob it receives on another topic, adding `offset` to the sequence
// number. Written only against the installed SDK (find_package(peral)).
#include "peral/component.hpp"
#include "peral/msgs.hpp"

namespace relay {

class Relay : public peral::Component {
 public:
  struct Config {
    std::string in{"chatter"};
    std::string out{"chatter/relayed"};
    int offset{1000};  ///< added to each sequence number, so the receiver can tell relayed samples
  };

  void configure(peral::Context& ctx) override {
    ctx.param("in", cfg_.in, "Topic to read");
    ctx.param("out", cfg_.out, "Topic to write");
    ctx.param("offset", cfg_.offset, "Added to each sequence number");
    pub_ = ctx.publish<peral::msg::Blob>(cfg_.out, peral::Qos::state());
    ctx.subscribe<peral::msg::Blob>(cfg_.in,
                                    [this](const std::shared_ptr<const peral::msg::Blob>& m) {
                                      peral::msg::Blob b = *m;
                                      b.seq(m->seq() + static_cast<std::uint64_t>(cfg_.offset));
                                      pub_.publish(std::move(b));
                                    });
  }

 private:
  Config cfg_;
  peral::Publisher<peral::msg::Blob> pub_;
};

}  // namespace relay

PERAL_REGISTER_COMPONENT(relay::Relay, "relay",
                         "Republishes Blob samples on another topic (out-of-tree example)")
