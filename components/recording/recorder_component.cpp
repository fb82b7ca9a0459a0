// recorder: writes the topics it is given to an MCAP file (ros2 profile: ros2msg schemas, CDR
// payloads), in any host: in-process and lossless inside a lockstep run, or over DDS from a
// station (`peral record`). log_time = the host clock when the message arrives (sim time in a
// lockstep run, so `peral play` can replay it at the same instants).
#include <chrono>
#include <set>

#include "peral/component.hpp"
#include "peral/recording/recordable_types.hpp"
#include "peral/recording/topic_writer.hpp"

namespace peral::recording {

class RecorderComponent : public Component {
 public:
  struct Config {
    std::string out;                    ///< .mcap path (required)
    std::vector<std::string> topics;    ///< "name" (a standard PERAL topic) or "name:pkg/msg/Type"
    std::uint64_t chunk_size{1 << 20};  ///< [B]
    double flush_period{1.0};           ///< [s] the open chunk reaches the disk at least this often
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.required_param("out", cfg_.out, "MCAP file to write (created or truncated)");
    ctx.param("topics", cfg_.topics, "Topics: name (standard PERAL topic) or name:pkg/msg/Type");
    ctx.param("chunk_size", cfg_.chunk_size, "Chunk size before it is closed and indexed", "B");
    ctx.param("flush_period", cfg_.flush_period, "Close the open chunk at least this often", "s");
    if (cfg_.topics.empty()) ctx.fail_param("topics", "no topics to record");
    if (!ctx.dry_run()) {
      std::string err;
      McapWriterOptions o;
      o.chunk_size = cfg_.chunk_size;
      if (!writer_.open(cfg_.out, o, &err)) ctx.fail_param("out", err);
    }
    std::set<std::string> listed;
    for (auto& spec : cfg_.topics) {
      auto colon = spec.find(':');
      std::string topic = spec.substr(0, colon);
      const KnownTopic* known = find_known_topic(topic);
      std::string type = colon != std::string::npos ? spec.substr(colon + 1)
                         : known                    ? known->ros2_type
                                                    : "";
      if (type.empty())
        ctx.fail_param("topics", "topic '" + topic +
                                     "' is not a standard PERAL topic: give its type as " + topic +
                                     ":pkg/msg/Type");
      const RecordableType* rt = find_recordable(type);
      if (!rt)
        ctx.fail_param("topics", "unknown message type '" + type + "' for topic '" + topic + "'");
      Qos qos = known && known->ros2_type == rt->ros2_name ? known->qos : Qos::sensor(50);
      qos.depth = std::max(qos.depth, 100);
      std::uint16_t channel = 0;
      if (!listed.insert(topic).second)
        ctx.fail_param("topics", "topic '" + topic + "' is listed twice");
      if (!ctx.dry_run() && (channel = writer_.channel(topic, *rt)) == 0)
        ctx.fail_param("topics", "too many topics or types for one MCAP file (65535)");
      rt->subscribe(ctx, topic, qos, [this, channel](const std::shared_ptr<const void>& m) {
        record(channel, m.get());
      });
    }
    ctx.timer(cfg_.flush_period, [this] { writer_.flush(); });
  }

  void start() override { wall_start_ = std::chrono::steady_clock::now(); }

  void stop() override {
    if (!writer_.is_open()) return;
    bool ok = writer_.close();
    auto& s = writer_.stats();
    double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    double span = s.messages ? static_cast<double>(s.end_time - s.start_time) * 1e-9 : 0;
    ctx_->log().info("recorded {} messages ({:.1f} MB, {} chunks, {:.1f} s of data) to {}{}",
                     s.messages, static_cast<double>(s.bytes_written) / 1e6, s.chunks, span,
                     cfg_.out, ok ? "" : " — " + writer_.error());
    ctx_->report(ok ? DiagLevel::Ok : DiagLevel::Error, ok ? "recording closed" : writer_.error(),
                 {{"messages", double(s.messages)},
                  {"bytes", double(s.bytes_written)},
                  {"write_seconds", write_seconds_},
                  {"wall_seconds", wall},
                  {"dropped", double(failed_)}});
  }

 private:
  void record(std::uint16_t channel, const void* msg) {
    if (!writer_.is_open()) return;
    auto t0 = std::chrono::steady_clock::now();
    auto now = static_cast<std::uint64_t>(std::max<std::int64_t>(0, ctx_->now().ns));
    if (!writer_.write(channel, msg, now)) ++failed_;
    write_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  Context* ctx_{nullptr};
  Config cfg_;
  TopicWriter writer_;
  std::uint64_t failed_{0};
  double write_seconds_{0};
  std::chrono::steady_clock::time_point wall_start_{};
};

}  // namespace peral::recording

PERAL_REGISTER_COMPONENT(
    peral::recording::RecorderComponent, "recorder",
    "Records topics to an MCAP file (ros2msg schemas, CDR payloads, chunked, indexed)")
