#include "harness.hpp"

#include "peral/host/host.hpp"

namespace peral::testing {

Harness::Harness(HarnessOptions opts) {
  host::HostConfig cfg;
  cfg.name = "harness";
  cfg.sim_clock = true;
  cfg.seed = opts.seed;
  cfg.plugin_path = opts.plugin_path;
  cfg.dds.enabled = opts.dds;
  cfg.domain_id = opts.domain_id;
  cfg.source = "<harness>";
  host_ = std::make_unique<host::Host>(cfg);
  host_->configure();
}

Harness::~Harness() {
  stop();
}

void Harness::add(const std::string& type, const std::string& name, const std::string& params_yaml,
                  const std::string& remaps_yaml) {
  host::ComponentConfig c;
  c.type = type;
  c.name = name;
  c.params = YAML::Load(params_yaml);
  if (c.params.IsNull()) c.params = YAML::Node(YAML::NodeType::Map);
  auto r = YAML::Load(remaps_yaml);
  if (r.IsMap())
    for (auto it = r.begin(); it != r.end(); ++it)
      c.remaps[it->first.as<std::string>()] = it->second.as<std::string>();
  host_->add_component(c);
}

void Harness::start() {
  host_->start();
}
void Harness::run_for(double seconds) {
  host_->run_for(seconds);
}
void Harness::spin() {
  host_->spin();
}
Time Harness::now() const {
  return host_->now();
}
bool Harness::failed(const std::string& name) const {
  return host_->failed(name);
}
void Harness::stop() {
  if (host_) host_->stop();
}
host::Host& Harness::host() {
  return *host_;
}

void Harness::inject_erased(const std::string& topic, const TypeOps& ops, Qos qos,
                            std::shared_ptr<const void> msg) {
  host_->publish_external(topic, ops, qos, std::move(msg));
}
void Harness::subscribe_erased(const std::string& topic, const TypeOps& ops, Qos qos,
                               std::function<void(const std::shared_ptr<const void>&)> cb) {
  host_->subscribe_external(topic, ops, qos, std::move(cb));
}

}  // namespace peral::testing
