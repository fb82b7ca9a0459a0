#pragma once
// The host's topic table: one entry per topic (type, QoS, who publishes and subscribes) and
// in-process delivery, which posts the publisher's shared_ptr to each subscriber's mailbox,
// bounded by the subscription's QoS depth (keep-last: the oldest waiting sample is dropped and
// counted on the topic; see peral/qos.hpp for the policy per kind).
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "peral/context.hpp"
#include "peral/host/host.hpp"

namespace peral::host {

struct Slot;

struct CallbackStats;

struct Subscriber {
  Slot* slot;
  std::shared_ptr<const detail::ErasedCallback>
      cb;                         // shared: queued deliveries outlive list growth
  CallbackStats* stats{nullptr};  // profiling off: null
  std::size_t depth{1};           ///< the subscription's QoS depth: most samples waiting
};

struct TopicEntry {
  std::string name;
  const TypeOps* ops{nullptr};
  Qos qos;
  std::vector<std::string> publishers, subscribers;  ///< names, for `peral check`
  bool dds_writer{false}, dds_reader{false};
  std::atomic<std::uint64_t> published{0};  ///< deliver() calls (local publish or DDS sample)
  std::atomic<std::uint64_t> delivered{0};  ///< subscriber callbacks run
  std::atomic<std::uint64_t> dropped{0};    ///< discarded by full keep-last queues

  /// Add a subscriber; safe while another thread delivers (the list is copied on write).
  void add_subscriber(Subscriber s);
  /// The subscribers as of now (a snapshot that later additions do not change).
  std::shared_ptr<const std::vector<Subscriber>> subscribers_now() const;

 private:
  mutable std::mutex subs_mu_;
  std::shared_ptr<const std::vector<Subscriber>> subs_{
      std::make_shared<const std::vector<Subscriber>>()};
};

class TopicRegistry {
 public:
  /// Find or create `name` (the first user sets type and QoS). Throws ConfigError when `ops`
  /// differs from the topic's type. Call with mutex() held.
  TopicEntry& entry(const std::string& name, const TypeOps& ops, const Qos& qos,
                    const std::string& who);
  /// Post `msg` to every subscriber that has not failed; a subscriber with `depth` samples
  /// already waiting loses its oldest (counted in `dropped`).
  static void deliver(TopicEntry& t, const std::shared_ptr<const void>& msg);
  std::vector<Host::TopicInfo> info() const;
  std::vector<TopicProfile> counters() const;
  struct Drops {
    std::string topic;
    Qos::Kind kind;
    std::uint64_t dropped;
  };
  std::vector<Drops> drops() const;
  /// Guards the table (entries are never removed, so references stay valid).
  std::mutex& mutex() { return mu_; }

 private:
  std::map<std::string, TopicEntry> topics_;
  mutable std::mutex mu_;
};

}  // namespace peral::host
