// thrower: a component that fails on purpose after N timer ticks (fault-handling tests).
#include "peral/component.hpp"
#include "peral/msgs.hpp"

#include <stdexcept>

namespace peral::testing {

class ThrowerComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx.param("after_ticks", after_, "Throw on this tick", "ticks");
    ctx.param("period", period_, "Timer period", "s", Range::closed(1e-4, 3600));
    ctx.timer(period_, [this] {
      if (++ticks_ >= after_)
        throw std::runtime_error("thrower: deliberate failure at tick " + std::to_string(ticks_));
    });
  }

 private:
  int after_{3};
  double period_{0.1};
  int ticks_{0};
};

}  // namespace peral::testing

PERAL_REGISTER_COMPONENT(peral::testing::ThrowerComponent, "thrower",
                         "Throws from its timer after N ticks (tests fault handling)")
