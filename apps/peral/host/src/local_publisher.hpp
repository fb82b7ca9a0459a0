#pragma once
// A component's publisher handle: in-process delivery through the host, plus the topic's DDS
// writer. Publishing in a dry run does nothing.
#include "host_impl.hpp"

namespace peral::host {

class LocalPublisher : public detail::PublisherBase {
 public:
  LocalPublisher(Host::Impl* h, TopicEntry* t) : h_(h), t_(t) {}
  void publish(std::shared_ptr<const void> msg) override {
    if (!h_->dry_run) h_->publish(*t_, std::move(msg));
  }
  const std::string& topic() const override { return t_->name; }
  std::size_t remote_subscribers() const override {
    return h_->bridge ? h_->bridge->remote_readers(t_->name) : 0;
  }
  std::size_t local_subscribers() const override {
    std::size_t n = 0;
    for (const auto& s : *t_->subscribers_now())
      if (!s.slot->failed) ++n;
    return n;
  }

 private:
  Host::Impl* h_;
  TopicEntry* t_;
};

}  // namespace peral::host
