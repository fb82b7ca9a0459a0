// Test-only component with a required param and a choice param.
#include "peral/component.hpp"

namespace {
class Required : public peral::Component {
 public:
  void configure(peral::Context& ctx) override {
    ctx.required_param("path", path_, "A file the component needs");
    ctx.choice_param("mode", mode_, {"off", "fixed", "adaptive"}, "Operating mode");
    ctx.param("gain", gain_, "A gain", "1/s");
  }

 private:
  std::string path_;
  std::string mode_{"off"};
  double gain_{1.0};
};
}  // namespace

PERAL_REGISTER_COMPONENT(Required, "test_required",
                         "Test component with required and choice params")
