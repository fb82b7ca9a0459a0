#pragma once
// Context: everything a component may use — params, publishers, subscriptions, timers, clock,
// logger, diagnostics. The host implements it; a component keeps a pointer to it (the
// Context outlives the component). Callbacks of one component never run concurrently.
#include <spdlog/logger.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "peral/errors.hpp"
#include "peral/message_traits.hpp"
#include "peral/param_range.hpp"
#include "peral/qos.hpp"
#include "peral/time.hpp"

namespace peral {

/// One declared parameter, as `peral components describe` prints it.
struct ParamDecl {
  std::string key;
  std::string type;           ///< "double", "int", "bool", "string", "list", "map", ...
  std::string unit;           ///< e.g. "m", "rad/s"; empty if unitless
  std::string doc;            ///< one line
  std::string default_value;  ///< YAML text of the default
  bool required{false};
  std::vector<std::string> choices;  ///< non-empty for enumerations
  std::optional<Range> range;        ///< numeric params: valid values (each element of a list)
  std::function<void(const YAML::Node&)>
      assign;                      ///< converts and stores; throws on bad type, ConfigError on NaN
  std::function<void()> validate;  ///< with `range`: checks the stored value; throws ConfigError
};

enum class DiagLevel : std::uint8_t { Ok = 0, Warn = 1, Error = 2 };

namespace detail {
template <class T>
struct ParamTypeName {
  static constexpr const char* value = "yaml";
};
template <>
struct ParamTypeName<bool> {
  static constexpr const char* value = "bool";
};
template <>
struct ParamTypeName<int> {
  static constexpr const char* value = "int";
};
template <>
struct ParamTypeName<std::int64_t> {
  static constexpr const char* value = "int";
};
template <>
struct ParamTypeName<std::uint64_t> {
  static constexpr const char* value = "uint";
};
template <>
struct ParamTypeName<double> {
  static constexpr const char* value = "double";
};
template <>
struct ParamTypeName<std::string> {
  static constexpr const char* value = "string";
};
template <>
struct ParamTypeName<std::vector<double>> {
  static constexpr const char* value = "list<double>";
};
template <>
struct ParamTypeName<std::vector<std::string>> {
  static constexpr const char* value = "list<string>";
};
template <>
struct ParamTypeName<YAML::Node> {
  static constexpr const char* value = "map";
};

// A configured NaN is never a valid setting (it passes every `<` check and then poisons the math).
template <class T>
void reject_nan(const std::string& key, const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) throw ConfigError(key, "NaN is not a valid value");
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::isnan(v[i]))
        throw ConfigError(key, "element " + std::to_string(i) + " is NaN, not a valid value");
  }
}

/// Param types a Range can bound: numbers (not bool) and lists of doubles (each element).
template <class T>
inline constexpr bool kRangeable =
    (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) || std::is_same_v<T, std::vector<double>>;

template <class T>
void check_range(const std::string& key, const T& v, const Range& r, const std::string& unit) {
  if constexpr (std::is_same_v<T, std::vector<double>>) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!r.contains(v[i]))
        throw ConfigError(key, "element " + std::to_string(i) + " " + r.violation(v[i], unit));
  } else {
    if (!r.contains(static_cast<double>(v)))
      throw ConfigError(key, r.violation(static_cast<double>(v), unit));
  }
}

/// Type-erased publisher handle, implemented by the host.
class PublisherBase {
 public:
  virtual ~PublisherBase() = default;
  virtual void publish(std::shared_ptr<const void> msg) = 0;
  virtual const std::string& topic() const = 0;
  virtual std::size_t remote_subscribers() const = 0;
  /// In-process subscriptions of the topic whose component has not failed.
  virtual std::size_t local_subscribers() const = 0;
};
using ErasedCallback = std::function<void(const std::shared_ptr<const void>&)>;
}  // namespace detail

/// Typed, movable, non-copyable publisher.
template <class T>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(std::shared_ptr<detail::PublisherBase> impl) : impl_(std::move(impl)) {}
  Publisher(Publisher&&) noexcept = default;
  Publisher& operator=(Publisher&&) noexcept = default;
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Zero-copy inside the process: subscribers receive this very object.
  void publish(std::shared_ptr<const T> msg) const {
    if (impl_) impl_->publish(std::static_pointer_cast<const void>(std::move(msg)));
  }
  void publish(T msg) const { publish(std::make_shared<const T>(std::move(msg))); }
  bool valid() const { return impl_ != nullptr; }
  const std::string& topic() const { return impl_->topic(); }
  /// Readers of the topic now: in-process (live components) plus matched DDS readers. Lets a
  /// publisher skip building an expensive message nobody reads (keep it dirty: a reader that
  /// joins later gets it on the next period).
  std::size_t subscribers() const {
    return impl_ ? impl_->local_subscribers() + impl_->remote_subscribers() : 0;
  }

 private:
  std::shared_ptr<detail::PublisherBase> impl_;
};

class Context {
 public:
  virtual ~Context() = default;

  // ---- parameters: bind YAML `params:` entries to config struct fields ----
  /// Optional parameter: `value` holds the default and receives the configured value.
  template <class T>
  void param(const std::string& key, T& value, const std::string& doc,
             const std::string& unit = "") {
    declare_param(make_decl(key, value, doc, unit, false, std::nullopt));
  }
  /// Numeric parameter with its valid values: the host refuses anything outside `range` (the
  /// default included) in `run` and `check` alike, naming file, line, key, bounds and value.
  template <class T>
  void param(const std::string& key, T& value, const std::string& doc, const std::string& unit,
             const Range& range) {
    static_assert(detail::kRangeable<T>,
                  "a Range bounds numeric params (or lists of doubles) only");
    declare_param(make_decl(key, value, doc, unit, false, range));
  }
  /// Required parameter: configuring without it is an error naming the key.
  template <class T>
  void required_param(const std::string& key, T& value, const std::string& doc,
                      const std::string& unit = "") {
    declare_param(make_decl(key, value, doc, unit, true, std::nullopt));
  }
  /// String parameter restricted to `choices`.
  void choice_param(const std::string& key, std::string& value, std::vector<std::string> choices,
                    const std::string& doc) {
    auto d = make_decl(key, value, doc, "", false, std::nullopt);
    d.choices = std::move(choices);
    declare_param(std::move(d));
  }
  /// Throw a config error that the host reports with file, line and key.
  [[noreturn]] void fail_param(const std::string& key, const std::string& why) const {
    throw ConfigError(key, why);
  }

  // ---- topics ----
  template <class T>
  Publisher<T> publish(const std::string& topic, const Qos& qos = Qos::state()) {
    return Publisher<T>(make_publisher(topic, type_ops<T>(), qos));
  }
  /// `cb(const std::shared_ptr<const T>&)`, run on this component's executor.
  template <class T, class F>
  void subscribe(const std::string& topic, F&& cb, const Qos& qos = Qos::state()) {
    make_subscription(topic, type_ops<T>(), qos,
                      [f = std::forward<F>(cb)](const std::shared_ptr<const void>& m) {
                        f(std::static_pointer_cast<const T>(m));
                      });
  }

  // ---- time ----
  /// Periodic timer; first call at now() + period. Runs on this component's executor.
  virtual void timer(double period_s, std::function<void()> cb) = 0;
  virtual Time now() const = 0;
  virtual bool sim_clock() const = 0;

  // ---- identity, logging, diagnostics ----
  virtual const std::string& name() const = 0;
  virtual spdlog::logger& log() = 0;
  /// Seed for this component's randomness: derived from the host seed and the component name.
  virtual std::uint64_t seed() const = 0;
  /// Publish a Diagnostics sample for this component.
  virtual void report(DiagLevel level, const std::string& text,
                      const std::vector<std::pair<std::string, double>>& counters = {}) = 0;
  /// Ask the host to stop the run (e.g. the trajectory is finished).
  virtual void request_shutdown(const std::string& reason) = 0;
  /// True while the host only checks/describes the config: do not open files or devices.
  virtual bool dry_run() const = 0;

 protected:
  virtual void declare_param(ParamDecl decl) = 0;
  virtual std::shared_ptr<detail::PublisherBase> make_publisher(const std::string& topic,
                                                                const TypeOps& ops,
                                                                const Qos& qos) = 0;
  virtual void make_subscription(const std::string& topic, const TypeOps& ops, const Qos& qos,
                                 detail::ErasedCallback cb) = 0;

 private:
  template <class T>
  static ParamDecl make_decl(const std::string& key, T& value, const std::string& doc,
                             const std::string& unit, bool required,
                             const std::optional<Range>& range) {
    ParamDecl d;
    d.key = key;
    d.type = detail::ParamTypeName<T>::value;
    d.unit = unit;
    d.doc = doc;
    d.required = required;
    YAML::Emitter e;
    e << YAML::Flow << YAML::Node(value);
    d.default_value = e.c_str();
    d.range = range;
    d.assign = [&value, key](const YAML::Node& n) {
      T v = n.as<T>();
      detail::reject_nan(key, v);
      value = std::move(v);
    };
    if constexpr (detail::kRangeable<T>)
      if (range)
        d.validate = [&value, key, r = *range, unit] { detail::check_range(key, value, r, unit); };
    return d;
  }
};

}  // namespace peral
