// player: publishes an MCAP recording into the host, so any component can rerun on recorded
// data. On the sim clock each message goes out at its recorded log_time (a lockstep host then
// runs as fast as the CPU allows, and a recording made in a lockstep run replays at the very
// instants it was made); on the system clock at the recorded spacing divided by `rate`.
#include <map>
#include <set>

#include "peral/component.hpp"
#include "peral/msgs.hpp"
#include "peral/recording/mcap_reader.hpp"
#include "peral/recording/recordable_types.hpp"
#include "peral/recording/topic_reader.hpp"

namespace peral::recording {

class PlayerComponent : public Component {
 public:
  struct Config {
    std::string file;                 ///< .mcap to play (required)
    std::vector<std::string> topics;  ///< only these (empty: every channel of a known type)
    double rate{1.0};                 ///< system clock: playback speed (2 = twice as fast)
    double tick{0.001};               ///< [s] timer period that releases due messages
    bool exit_at_end{true};           ///< ask the host to stop when the file is played
  };

  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.required_param("file", cfg_.file, "MCAP recording to play");
    ctx.param("topics", cfg_.topics, "Topics to play (empty: all of a known type)");
    ctx.param("rate", cfg_.rate, "System clock only: playback speed factor");
    ctx.param("tick", cfg_.tick, "Timer period releasing due messages", "s");
    ctx.param("exit_at_end", cfg_.exit_at_end, "Stop the host when the recording is played");
    if (!(cfg_.rate > 0)) ctx.fail_param("rate", "must be > 0");
    if (ctx.dry_run()) return;
    // First pass: the channels (a recording may add one mid-file), so every publisher exists
    // before the host starts.
    std::string err;
    McapReader scan;
    if (!scan.open(cfg_.file, &err)) ctx.fail_param("file", err);
    McapMessage m;
    while (scan.next(m)) {}
    if (scan.status().state == McapReadStatus::State::Error)
      ctx.fail_param("file", scan.status().error);
    const std::set<std::string> wanted(cfg_.topics.begin(), cfg_.topics.end());
    std::set<std::string> missing = wanted;
    for (auto& [id, ch] : scan.channels()) {
      const std::string topic = TopicReader::ros_topic(ch);
      if (!wanted.empty() && !wanted.count(topic)) continue;
      const RecordableType* rt = TopicReader::channel_type(scan, ch);
      if (!rt) {
        auto s = scan.schemas().find(ch.schema_id);
        ctx.log().warn("{}: channel {} ({}) is not a PERAL type over CDR: skipped", cfg_.file,
                       ch.topic, s == scan.schemas().end() ? "no schema" : s->second.name);
        continue;
      }
      const KnownTopic* known = find_known_topic(topic);
      Qos qos = known && known->ros2_type == rt->ros2_name ? known->qos : Qos::state();
      channels_[id] = {rt, rt->advertise(ctx, topic, qos)};
      missing.erase(topic);
    }
    for (auto& t : missing) ctx.log().warn("{}: no channel for topic '{}'", cfg_.file, t);
    // The components' last word, said when the recording ends: a replay that produced nothing
    // (an odometry that never initialised, say) then says why instead of ending quietly.
    bool plays_diagnostics = false;
    for (auto& [id, ch] : scan.channels())
      plays_diagnostics |= channels_.count(id) && TopicReader::ros_topic(ch) == "diagnostics";
    if (!plays_diagnostics)
      ctx.subscribe<msg::Diagnostics>(
          "diagnostics",
          [this](const std::shared_ptr<const msg::Diagnostics>& d) {
            last_word_[d->component()] = {d->level(), d->text()};
          },
          Qos::state(50));
    if (!reader_.open(cfg_.file, &err)) ctx.fail_param("file", err);
    ctx.timer(cfg_.tick, [this] { release(); });
  }

 private:
  struct Channel {
    const RecordableType* type;
    ErasedPublish publish;
  };

  // Publish every message whose (mapped) time has come; at the end, stop the host one tick
  // later, after the lockstep host has delivered the last messages.
  void release() {
    const std::int64_t now = ctx_->now().ns;
    if (done_) {
      if (cfg_.exit_at_end && !asked_) {
        asked_ = true;
        ctx_->log().info("played {} messages from {} ({} undecodable)", played_, cfg_.file, bad_);
        for (const auto& [component, word] : last_word_)
          if (word.first >= msg::Diagnostics_Constants::WARN)
            ctx_->log().warn("at the end of the recording {} reports {}: {}", component,
                             word.first >= msg::Diagnostics_Constants::ERROR ? "ERROR" : "WARN",
                             word.second);
        ctx_->request_shutdown("recording played");
      }
      return;
    }
    for (;;) {
      if (!have_next_) {
        if (!reader_.next(next_)) {
          done_ = true;
          if (reader_.status().state != McapReadStatus::State::Complete)
            ctx_->log().warn("{}: {}", cfg_.file, reader_.status().error);
          return;
        }
        have_next_ = true;
        if (!origin_set_) {
          origin_set_ = true;
          first_log_ = static_cast<std::int64_t>(next_.log_time);
          start_ = now;
        }
      }
      if (due(next_) > now) return;
      have_next_ = false;
      auto it = channels_.find(next_.channel_id);
      if (it == channels_.end()) continue;
      auto msg = it->second.type->from_cdr(next_.data.data(), next_.data.size());
      if (!msg) {
        ++bad_;
        continue;
      }
      it->second.publish(std::move(msg));
      ++played_;
    }
  }

  std::int64_t due(const McapMessage& m) const {
    // A lockstep recording replays at its recorded instants. One made on the system clock
    // (log_time since 1970, e.g. `peral record` over DDS) starts more than an hour after the sim
    // clock: it is shifted to start now, else the host would step through decades of ticks.
    constexpr std::int64_t kHour = 3'600'000'000'000;
    if (ctx_->sim_clock() && first_log_ - start_ < kHour)
      return static_cast<std::int64_t>(m.log_time);
    if (ctx_->sim_clock()) return start_ + (static_cast<std::int64_t>(m.log_time) - first_log_);
    return start_ +
           static_cast<std::int64_t>(
               static_cast<double>(static_cast<std::int64_t>(m.log_time) - first_log_) / cfg_.rate);
  }

  Context* ctx_{nullptr};
  Config cfg_;
  McapReader reader_;
  std::map<std::uint16_t, Channel> channels_;
  McapMessage next_;
  bool have_next_{false}, done_{false}, asked_{false}, origin_set_{false};
  std::int64_t first_log_{0}, start_{0};
  std::uint64_t played_{0}, bad_{0};
  std::map<std::string, std::pair<std::uint8_t, std::string>> last_word_;  // level, text
};

}  // namespace peral::recording

PERAL_REGISTER_COMPONENT(
    peral::recording::PlayerComponent, "player",
    "Publishes an MCAP recording into the host (recorded instants on the sim clock)")
