#pragma once
// QoS by topic kind, as the design says: sensor, state, latched.
#include <cstdint>
#include <string>

namespace peral {

struct Qos {
  enum class Kind : std::uint8_t { Sensor, State, Latched };
  Kind kind{Kind::State};
  int depth{10};  ///< keep-last history depth [samples]

  static Qos sensor(int depth = 5) { return {Kind::Sensor, depth}; }  ///< best effort, keep last
  static Qos state(int depth = 10) { return {Kind::State, depth}; }   ///< reliable, keep last
  static Qos latched() { return {Kind::Latched, 1}; }  ///< reliable + transient local
  const char* name() const;
};

}  // namespace peral
