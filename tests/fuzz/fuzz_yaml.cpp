// libFuzzer: a host config (YAML) through the validation `peral check` and `peral run` share:
// parse_host_config (host section, components, duplicate keys, NaN, bounds), then each
// component's params bound the way Host::add_component binds them, against a component that
// declares one param of every kind (ranged double/int/list, bool, string, choice, map, required).
// Contract: any input ends in a parsed config or a ConfigProblem whose message starts with the
// file name (exit 2 in the CLI); no other exception escapes, nothing hangs or crashes.
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "config_locator.hpp"
#include "param_binder.hpp"
#include "peral/context.hpp"
#include "peral/errors.hpp"
#include "peral/host/host_config.hpp"

using namespace peral;
using namespace peral::host;

namespace {

// A Context that only binds params (what configure() of a component does first).
class BindingContext final : public Context {
 public:
  explicit BindingContext(const ParamBinder& b) : binder_(b) {}
  std::vector<ParamDecl> declared;

  void timer(double, std::function<void()>) override {}
  Time now() const override { return {}; }
  bool sim_clock() const override { return true; }
  const std::string& name() const override { return name_; }
  spdlog::logger& log() override {
    static auto l =
        std::make_shared<spdlog::logger>("fuzz", std::make_shared<spdlog::sinks::null_sink_mt>());
    return *l;
  }
  std::uint64_t seed() const override { return 1; }
  void report(DiagLevel, const std::string&,
              const std::vector<std::pair<std::string, double>>&) override {}
  void request_shutdown(const std::string&) override {}
  bool dry_run() const override { return true; }

 protected:
  void declare_param(ParamDecl d) override { binder_.declare(std::move(d), declared); }
  std::shared_ptr<detail::PublisherBase> make_publisher(const std::string&, const TypeOps&,
                                                        const Qos&) override {
    return nullptr;
  }
  void make_subscription(const std::string&, const TypeOps&, const Qos&,
                         detail::ErasedCallback) override {}

 private:
  const ParamBinder& binder_;
  std::string name_{"fuzz"};
};

struct Params {
  double rate{10.0};
  int count{3};
  bool on{true};
  std::string path{"x"}, mode{"a"}, need;
  std::vector<double> list{1.0, 2.0};
  std::int64_t big{0};
  YAML::Node map{YAML::NodeType::Map};
};

void configure(Context& ctx, Params& p) {
  ctx.param("rate", p.rate, "a rate", "Hz", Range::closed(1e-3, 1e4));
  ctx.param("count", p.count, "a count", "", Range::closed(0, 100));
  ctx.param("on", p.on, "a switch");
  ctx.param("path", p.path, "a path");
  ctx.choice_param("mode", p.mode, {"a", "b"}, "a mode");
  ctx.param("list", p.list, "a list", "m", Range::positive(100.0));
  ctx.param("big", p.big, "a big integer");
  ctx.param("map", p.map, "a map");
  ctx.required_param("need", p.need, "a required value");
}

// Host::add_component's binding and its messages (host.cpp), for one component entry.
void bind(const ComponentConfig& c, const std::string& source) {
  const ConfigLocator locate(source);
  const ParamBinder binder(c.params, true);
  BindingContext ctx(binder);
  Params p;
  try {
    configure(ctx, p);
    binder.reject_undeclared(ctx.declared, c.type);
  } catch (const ConfigError& e) {
    throw ConfigProblem(locate.param(c, e.key()) + ": " + e.what());
  } catch (const std::exception& e) {
    throw ConfigProblem(locate.component(c) + ": configure failed: " + e.what());
  }
  if (std::isnan(p.rate) || p.rate < 1e-3 || p.rate > 1e4 || p.count < 0 || p.count > 100)
    std::abort();  // a value outside its range was bound
  for (double v : p.list)
    if (!(v > 0 && v <= 100)) std::abort();
  if (p.mode != "a" && p.mode != "b") std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;  // load_host_config: "FILE:LINE: YAML syntax error"
  }
  try {
    const HostConfig cfg = parse_host_config(root, "fuzz.yaml", "/nonexistent");
    for (const auto& c : cfg.components) bind(c, cfg.source);
  } catch (const ConfigProblem& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
