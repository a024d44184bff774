#pragma once
/// Typed configuration schema: one `visit_config(Visitor&, T&)` per config struct
/// describes every key (default = the struct's in-class initialiser, unit, range,
/// description). The same description loads and checks a YAML file, and prints the
/// reference documentation (`antiswing config-docs`).
///
/// Errors: every problem is a ConfigError whose message is one line:
///   "<file>: key '<a.b.c>': value '<v>': expected <what>"
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace antiswing::config {

/// A bad configuration file. what() is the one-line message for the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A rule across keys broken (e.g. omega_min < omega_max), thrown by a struct's
/// `check_config(const T&)` (found by ADL). load_file and validate run that check after
/// every key is loaded and in range, and turn this into a ConfigError naming the file.
class RuleViolation : public std::invalid_argument {
 public:
  RuleViolation(std::string key, std::string value, std::string expected)
      : std::invalid_argument(key + ": value '" + value + "': expected " + expected),
        key_(std::move(key)),
        value_(std::move(value)),
        expected_(std::move(expected)) {}
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] const std::string& value() const { return value_; }
  [[nodiscard]] const std::string& expected() const { return expected_; }

 private:
  std::string key_, value_, expected_;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// What a numeric key means: unit, closed range [min, max], description, and, if
/// `allowed` is not empty, the only values it may take (e.g. kSigns).
struct Meta {
  std::string_view unit = "";
  double min = -kInf;
  double max = kInf;
  std::string_view description = "";
  std::span<const double> allowed = {};
};

/// The set {-1, +1} of a sign key (`.allowed = config::kSigns`).
inline constexpr std::array<double, 2> kSigns{-1.0, 1.0};

/// Walks a config struct. Implemented by the YAML loader and the doc writer.
class Visitor {
 public:
  virtual ~Visitor() = default;
  virtual void number(std::string_view key, double& value, const Meta& meta) = 0;
  virtual void integer(std::string_view key, std::int64_t& value, const Meta& meta) = 0;
  virtual void boolean(std::string_view key, bool& value, std::string_view description) = 0;
  virtual void text(std::string_view key, std::string& value, std::string_view description) = 0;
  /// A string restricted to `allowed`.
  virtual void choice(std::string_view key, std::string& value, const std::vector<std::string>& allowed,
                      std::string_view description) = 0;
  /// A list of numbers; `size` = 0 accepts any length, otherwise exactly `size`. Each element in meta's range.
  virtual void numbers(std::string_view key, std::vector<double>& value, std::size_t size, const Meta& meta) = 0;
  /// A list of strings (any length). Visitors that cannot handle it keep the default, which
  /// throws std::logic_error.
  virtual void texts(std::string_view key, std::vector<std::string>& value, std::string_view description);
  /// A nested map.
  virtual void section(std::string_view key, std::string_view description,
                       const std::function<void(Visitor&)>& body) = 0;
  /// A list of maps: `resize(n)` is called before `element(v, i)` for i < n.
  virtual void list(std::string_view key, std::string_view description, const std::function<std::size_t()>& size,
                    const std::function<void(std::size_t)>& resize,
                    const std::function<void(Visitor&, std::size_t)>& element) = 0;
};

// ---- typed helpers on top of the Visitor -----------------------------------

inline void field(Visitor& v, std::string_view key, double& value, const Meta& meta) { v.number(key, value, meta); }

// clang-format 14 cannot lay out requires-clauses: they are kept as written.
// clang-format off
template <class I>
  requires(std::is_integral_v<I> && !std::is_same_v<I, bool>)
void field(Visitor& v, std::string_view key, I& value, const Meta& meta) {
  // clang-format on
  auto tmp = static_cast<std::int64_t>(value);
  Meta m = meta;
  if constexpr (std::is_unsigned_v<I>) m.min = std::max(m.min, 0.0);
  v.integer(key, tmp, m);
  value = static_cast<I>(tmp);
}

inline void field(Visitor& v, std::string_view key, bool& value, std::string_view description) {
  v.boolean(key, value, description);
}

inline void field(Visitor& v, std::string_view key, std::string& value, std::string_view description) {
  v.text(key, value, description);
}

template <std::size_t N>
void field(Visitor& v, std::string_view key, std::array<double, N>& value, const Meta& meta) {
  std::vector<double> tmp(value.begin(), value.end());
  v.numbers(key, tmp, N, meta);
  for (std::size_t i = 0; i < N; ++i) value[i] = tmp[i];
}

inline void field(Visitor& v, std::string_view key, std::vector<double>& value, const Meta& meta) {
  v.numbers(key, value, 0, meta);
}

inline void field(Visitor& v, std::string_view key, std::vector<std::string>& value, std::string_view description) {
  v.texts(key, value, description);
}

/// A nested struct with its own `visit_config(Visitor&, T&)` (found by ADL).
template <class T>
// clang-format off
void field(Visitor& v, std::string_view key, T& sub, std::string_view description)
  requires requires(Visitor& vv, T& t) { visit_config(vv, t); }
// clang-format on
{
  v.section(key, description, [&sub](Visitor& inner) { visit_config(inner, sub); });
}

/// One value of an option enum and its name in the file.
template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// An option stored as the enum E, written in the file as one of the names of `names`: the
/// string is converted once, at load, and an unknown name is rejected there (one of {...}).
template <class E, std::size_t N>
void choice(Visitor& v, std::string_view key, E& value, const std::array<EnumName<E>, N>& names,
            std::string_view description) {
  std::vector<std::string> allowed;
  std::string text;
  for (const auto& n : names) {
    allowed.emplace_back(n.name);
    if (n.value == value) text = n.name;
  }
  v.choice(key, text, allowed, description);
  for (const auto& n : names)
    if (n.name == text) value = n.value;
}

/// The name of `value` in `names` ("" if it has none).
template <class E, std::size_t N>
std::string_view name_of(E value, const std::array<EnumName<E>, N>& names) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "";
}

/// A list of structs, each with `visit_config(Visitor&, T&)`.
template <class T>
void list(Visitor& v, std::string_view key, std::vector<T>& items, std::string_view description) {
  v.list(
      key, description, [&items] { return items.size(); }, [&items](std::size_t n) { items.resize(n); },
      [&items](Visitor& inner, std::size_t i) { visit_config(inner, items[i]); });
}

}  // namespace antiswing::config
