#pragma once
// The Context a component sees: params bound by ParamBinder, topics and timers through the
// host, its own name, logger, seed and diagnostics.
#include "host_impl.hpp"
#include "param_binder.hpp"

namespace peral::host {

class ContextImpl : public Context {
 public:
  ContextImpl(Host::Impl* h, Slot* s) : h_(h), s_(s) {}
  void timer(double period_s, std::function<void()> cb) override {
    h_->add_timer(s_, period_s, std::move(cb));
  }
  Time now() const override { return h_->clock.now(); }
  bool sim_clock() const override { return h_->cfg.sim_clock; }
  const std::string& name() const override { return s_->name; }
  spdlog::logger& log() override { return *s_->log; }
  std::uint64_t seed() const override { return s_->seed; }
  void report(DiagLevel level, const std::string& text,
              const std::vector<std::pair<std::string, double>>& counters) override {
    h_->supervisor.report(*s_, level, text, counters);
  }
  void request_shutdown(const std::string& reason) override {
    h_->request_shutdown("shutdown: " + s_->name + ": " + reason);
  }
  bool dry_run() const override { return h_->dry_run; }

 protected:
  void declare_param(ParamDecl d) override {
    ParamBinder(s_->cfg.params, !h_->partial).declare(std::move(d), s_->params);
  }
  std::shared_ptr<detail::PublisherBase> make_publisher(const std::string& topic,
                                                        const TypeOps& ops,
                                                        const Qos& qos) override {
    return h_->make_publisher(s_, topic, ops, qos);
  }
  void make_subscription(const std::string& topic, const TypeOps& ops, const Qos& qos,
                         detail::ErasedCallback cb) override {
    h_->make_subscription(s_, topic, ops, qos, std::move(cb));
  }

 private:
  Host::Impl* h_;
  Slot* s_;
};

}  // namespace peral::host
