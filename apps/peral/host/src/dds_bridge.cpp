#include "peral/host/dds_bridge.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "peral/security/identity_check.hpp"
#include "peral/security/security_error.hpp"
#include <cstdlib>
#include <stdexcept>

namespace peral::host {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;

namespace {

void apply_qos(const Qos& q, dds::DataWriterQos& w) {
  w.reliability().kind = q.kind == Qos::Kind::Sensor ? dds::BEST_EFFORT_RELIABILITY_QOS
                                                     : dds::RELIABLE_RELIABILITY_QOS;
  w.durability().kind = q.kind == Qos::Kind::Latched ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                     : dds::VOLATILE_DURABILITY_QOS;
  w.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  w.history().depth = q.depth;
  w.data_sharing().off();  // it ignores transport settings; SHM transport is used instead
  w.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}
void apply_qos(const Qos& q, dds::DataReaderQos& r) {
  r.reliability().kind = q.kind == Qos::Kind::Sensor ? dds::BEST_EFFORT_RELIABILITY_QOS
                                                     : dds::RELIABLE_RELIABILITY_QOS;
  r.durability().kind = q.kind == Qos::Kind::Latched ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                     : dds::VOLATILE_DURABILITY_QOS;
  r.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  r.history().depth = q.depth;
  r.data_sharing().off();
  r.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// Participant QoS from the host's dds settings. Discovery as ROS 2 does it by default:
// SPDP multicast (239.255.0.1, port 7400 + 250 * domain) on every interface, plus unicast to the
// configured peers; `localhost_only` keeps everything on 127.0.0.1. User data may travel over
// any transport both sides share; Fast DDS prefers shared memory between processes of one host.
dds::DomainParticipantQos participant_qos(const DdsConfig& cfg, const std::string& name,
                                          int domain_id) {
  dds::DomainParticipantQos pq;
  pq.name(name);
  pq.transport().use_builtin_transports = false;
  if (cfg.shared_memory) {
    // Large segments so a 20k-point cloud (~400 kB) travels as one message, not 64 kB fragments.
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(8 * 1024 * 1024);
    shm->max_message_size(2 * 1024 * 1024);
    pq.transport().user_transports.push_back(shm);
  }
  if (cfg.udp) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    if (cfg.localhost_only)
      udp->interfaceWhiteList.push_back("127.0.0.1");
    else
      for (const auto& i : cfg.interfaces) udp->interfaceWhiteList.push_back(i);
    pq.transport().user_transports.push_back(udp);
    std::vector<std::string> peers =
        cfg.localhost_only ? std::vector<std::string>{"127.0.0.1"} : cfg.peers;
    auto add_peer = [&](const std::string& ip, std::uint32_t port) {
      eprosima::fastrtps::rtps::Locator_t loc;
      loc.kind = LOCATOR_KIND_UDPv4;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, ip);
      if (port) loc.port = port;
      pq.wire_protocol().builtin.initialPeersList.push_back(loc);
    };
    for (const auto& peer : peers) add_peer(peer, 0);
    // Explicit peers replace Fast DDS's default initial peers (the SPDP multicast group and the
    // shared-memory discovery port); keep announcing there too, so multicast discovery and
    // shared-memory-only hosts (`udp: false`) are still found.
    const auto spdp_port = static_cast<std::uint32_t>(7400 + 250 * domain_id);
    if (!peers.empty() && !cfg.localhost_only) add_peer("239.255.0.1", spdp_port);
    if (!peers.empty() && cfg.shared_memory) {
      eprosima::fastrtps::rtps::Locator_t shm;  // SHM multicast locator: kind SHM, address[0] = 'M'
      shm.kind = LOCATOR_KIND_SHM;
      shm.port = spdp_port;
      std::fill(std::begin(shm.address), std::end(shm.address), 0);
      shm.address[0] = 'M';
      pq.wire_protocol().builtin.initialPeersList.push_back(shm);
    }
  }
  return pq;
}

// DDS Security (OMG DDS Security 1.1 builtin plugins, as Fast DDS names them): PKI-DH
// authentication, Access-Permissions, AES-GCM-GMAC. The files are checked first, so a bad one is
// an error naming it rather than a participant that silently fails to authenticate.
void apply_security(const SecurityConfig& sec, dds::DomainParticipantQos& pq) {
  security::IdentityFiles f;
  try {
    f = security::identity_files(sec.dir, sec.identity);
    security::check_identity(f);
  } catch (const security::SecurityError& e) {
    throw ConfigProblem(std::string("DDS Security: ") + e.what());
  }
  auto uri = [](const std::string& p) { return "file://" + std::filesystem::absolute(p).string(); };
  auto& props = pq.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca_cert));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.cert));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.key));
  if (!f.crl.empty()) props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_crl", uri(f.crl));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca_cert));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

struct DdsBridge::Impl : public dds::DomainParticipantListener {
  struct WriterListener : dds::DataWriterListener {
    GuidPrefix_t self;
    std::atomic<int> remote{0};
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      GUID_t g = eprosima::fastrtps::rtps::iHandle2GUID(s.last_subscription_handle);
      if (std::getenv("PERAL_DDS_DEBUG"))
        std::fprintf(stderr, "matched change %d self=%d\n", s.current_count_change,
                     int(g.guidPrefix == self));
      if (g.guidPrefix == self) return;  // our own reader of the same topic
      remote += s.current_count_change;
    }
  };
  struct ReaderListener : dds::DataReaderListener {
    GuidPrefix_t self;
    const TypeOps* ops{nullptr};
    SampleFn on_sample;
    void on_data_available(dds::DataReader* reader) override {
      dds::SampleInfo info;
      for (;;) {
        auto sample = ops->make_sample();
        if (reader->take_next_sample(sample.get(), &info) != ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data) continue;
        if (info.sample_identity.writer_guid().guidPrefix == self)
          continue;  // delivered in-process
        on_sample(std::const_pointer_cast<const void>(sample));
      }
    }
  };
  struct Endpoint {
    dds::Topic* topic{nullptr};
    dds::DataWriter* writer{nullptr};
    dds::DataReader* reader{nullptr};
    bool latched{false};
    std::unique_ptr<WriterListener> wl;
    std::unique_ptr<ReaderListener> rl;
  };

  dds::DomainParticipant* participant{nullptr};
  dds::Publisher* publisher{nullptr};
  dds::Subscriber* subscriber{nullptr};
  std::map<std::string, Endpoint> endpoints;
  std::map<std::string, dds::TypeSupport> types;
  mutable std::mutex mu;  // endpoints
  mutable std::mutex
      seen_mu;  // discovery; separate: create_datawriter reports our own writer synchronously
  std::map<std::string, DiscoveredTopic> seen;  // keyed by topic name

  dds::Topic* topic_for(const std::string& name, const TypeOps& ops) {
    auto& ep = endpoints[name];
    if (ep.topic) return ep.topic;
    auto it = types.find(ops.name);
    if (it == types.end()) {
      dds::TypeSupport ts(ops.make_type_support());
      ts.register_type(participant);
      it = types.emplace(ops.name, ts).first;
    }
    ep.topic = participant->create_topic(dds_topic_name(name), it->second.get_type_name(),
                                         dds::TOPIC_QOS_DEFAULT);
    if (!ep.topic && sec.enabled())
      throw ConfigProblem("DDS Security: the permissions of identity '" + sec.identity + "' (" +
                          permissions_file() + ") allow neither publishing nor subscribing to '" +
                          name + "'");
    if (!ep.topic) throw std::runtime_error("DDS: cannot create topic " + name);
    return ep.topic;
  }
  SecurityConfig sec;  // of this participant (off when sec.dir is empty)
  std::string permissions_file() const {
    return security::identity_files(sec.dir, sec.identity).permissions;
  }

  void on_publisher_discovery(dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    note(info.info.topicName().to_string(), info.info.typeName().to_string(),
         info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ? 1 : 0,
         0);
  }
  void on_subscriber_discovery(dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    note(info.info.topicName().to_string(), info.info.typeName().to_string(), 0,
         info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER ? 1 : 0);
  }
  void note(std::string topic, const std::string& type, int w, int r) {
    if (topic.rfind("rt/", 0) == 0) topic = topic.substr(3);
    std::lock_guard lk(seen_mu);
    auto& d = seen[topic];
    d.name = topic;
    d.dds_type = type;
    d.writers += w;
    d.readers += r;
  }
};

DdsConfig effective_dds_config(const DdsConfig& cfg) {
  DdsConfig c = cfg;
  for (const char* var : {"PERAL_LOCALHOST_ONLY", "ROS_LOCALHOST_ONLY"})
    if (const char* v = std::getenv(var); v && std::string(v) == "1") c.localhost_only = true;
  return c;
}

DdsBridge::DdsBridge(int domain_id, const DdsConfig& config, const std::string& participant_name)
    : impl_(std::make_unique<Impl>()) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::StatusMask mask = dds::StatusMask::none();
  const DdsConfig cfg = effective_dds_config(config);
  if (!cfg.profile.empty() && cfg.security.enabled())
    throw ConfigProblem(
        "host.security cannot be combined with host.dds.profile (put the DDS Security properties "
        "in the profile)");
  if (!cfg.profile.empty()) {
    if (factory->load_XML_profiles_file(cfg.profile) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("DDS profile " + cfg.profile + " could not be loaded");
    impl_->participant =
        cfg.participant_profile.empty()
            ? factory->create_participant(domain_id, factory->get_default_participant_qos(),
                                          impl_.get(), mask)
            : factory->create_participant_with_profile(domain_id, cfg.participant_profile,
                                                       impl_.get(), mask);
  } else {
    auto pq = participant_qos(cfg, participant_name, domain_id);
    if (cfg.security.enabled()) apply_security(cfg.security, pq);
    impl_->sec = cfg.security;
    impl_->participant = factory->create_participant(domain_id, pq, impl_.get(), mask);
  }
  if (!impl_->participant && cfg.security.enabled())
    throw ConfigProblem(
        "DDS Security: Fast DDS refused the participant of identity '" + cfg.security.identity +
        "' (keystore " + cfg.security.dir +
        ") although its files passed the checks; run with FASTDDS log output for details");
  if (!impl_->participant)
    throw std::runtime_error("DDS: cannot create participant on domain " +
                             std::to_string(domain_id));
  impl_->participant->set_listener(impl_.get(), dds::StatusMask::none());
  impl_->publisher = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
}

DdsBridge::~DdsBridge() {
  if (!impl_->participant) return;
  impl_->participant->set_listener(nullptr);
  for (auto& [name, ep] : impl_->endpoints) {
    if (ep.writer) impl_->publisher->delete_datawriter(ep.writer);
    if (ep.reader) impl_->subscriber->delete_datareader(ep.reader);
  }
  impl_->participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

void DdsBridge::add_writer(const std::string& topic, const TypeOps& ops, const Qos& qos) {
  std::lock_guard lk(impl_->mu);
  auto* t = impl_->topic_for(topic, ops);
  auto& ep = impl_->endpoints[topic];
  if (ep.writer) return;
  dds::DataWriterQos wq = impl_->publisher->get_default_datawriter_qos();
  apply_qos(qos, wq);
  ep.latched = qos.kind == Qos::Kind::Latched;
  ep.wl = std::make_unique<Impl::WriterListener>();
  ep.wl->self = impl_->participant->guid().guidPrefix;
  ep.writer = impl_->publisher->create_datawriter(t, wq, ep.wl.get(),
                                                  dds::StatusMask::publication_matched());
  if (!ep.writer && impl_->sec.enabled())
    throw ConfigProblem("DDS Security: identity '" + impl_->sec.identity + "' may not publish '" +
                        topic + "' (its permissions: " + impl_->permissions_file() + ")");
  if (!ep.writer) throw std::runtime_error("DDS: cannot create writer for " + topic);
}

void DdsBridge::add_reader(const std::string& topic, const TypeOps& ops, const Qos& qos,
                           SampleFn on_sample) {
  std::lock_guard lk(impl_->mu);
  auto* t = impl_->topic_for(topic, ops);
  auto& ep = impl_->endpoints[topic];
  if (ep.reader) return;
  dds::DataReaderQos rq = impl_->subscriber->get_default_datareader_qos();
  apply_qos(qos, rq);
  ep.rl = std::make_unique<Impl::ReaderListener>();
  ep.rl->self = impl_->participant->guid().guidPrefix;
  ep.rl->ops = &ops;
  ep.rl->on_sample = std::move(on_sample);
  ep.reader =
      impl_->subscriber->create_datareader(t, rq, ep.rl.get(), dds::StatusMask::data_available());
  if (!ep.reader && impl_->sec.enabled()) {
    // A robot's own components subscribe to its telemetry in-process; only commands come from
    // outside, so a reader its permissions deny is not an error: the topic stays in-process.
    std::fprintf(
        stderr, "DDS Security: identity '%s' may not subscribe to '%s' over DDS: in-process only\n",
        impl_->sec.identity.c_str(), topic.c_str());
    return;
  }
  if (!ep.reader) throw std::runtime_error("DDS: cannot create reader for " + topic);
}

void DdsBridge::write(const std::string& topic, const void* msg) {
  Impl::Endpoint* ep;
  {
    std::lock_guard lk(impl_->mu);
    auto it = impl_->endpoints.find(topic);
    if (it == impl_->endpoints.end() || !it->second.writer) return;
    ep = &it->second;
  }
  if (!ep->latched && ep->wl->remote.load() <= 0)
    return;  // nobody outside listens: skip serialization
  ep->writer->write(const_cast<void*>(msg));
}

std::size_t DdsBridge::remote_readers(const std::string& topic) const {
  std::lock_guard lk(impl_->mu);
  auto it = impl_->endpoints.find(topic);
  if (it == impl_->endpoints.end() || !it->second.wl) return 0;
  return static_cast<std::size_t>(std::max(0, it->second.wl->remote.load()));
}

std::vector<DiscoveredTopic> DdsBridge::discovered() const {
  std::lock_guard lk(impl_->seen_mu);
  std::vector<DiscoveredTopic> out;
  for (auto& [k, v] : impl_->seen) out.push_back(v);
  return out;
}

}  // namespace peral::host
