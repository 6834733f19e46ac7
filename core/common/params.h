#pragma once
// Parameter structs and the one visitor that drives loading, saving and display.
//
// A parameter struct is a plain aggregate with default member initialisers (the default, its
// unit in the name's suffix: _m, _s, _mps, _rad, _deg, _hz, _px), a `void visit(ParamVisitor& v)`
// that names every field once with the range it may take, and a `void validate() const` for
// what a range cannot say (one field bounded by another), throwing ConfigError naming the
// field. Example:
//
//   struct PairParams {
//     double max_view_distance_m = 3.5;  // paper: d_max
//     double min_view_distance_m = 0.5;
//     void visit(ParamVisitor& v) {
//       v.value("max_view_distance_m", max_view_distance_m, ParamRange::positive());
//       v.value("min_view_distance_m", min_view_distance_m, ParamRange::nonNegative());
//     }
//     void validate() const {
//       checkThat(min_view_distance_m < max_view_distance_m, "min_view_distance_m", "must be below max_view_distance_m");
//     }
//   };
//
// validateParams() checks both: every declared range (a walk of visit(), nested groups and
// lists included, errors named by their full path) and validate(). Loading is strict
// (yaml_params.h): an unknown key is an error with its full path, a missing key keeps its
// default, and validateParams() runs after every load.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/errors.h"

namespace parallax {

/// The values a number may take, declared once beside its name (ParamVisitor::value).
struct ParamRange {
  enum class Kind : std::uint8_t { kAny, kPositive, kNonNegative, kBetween };
  Kind kind = Kind::kAny;
  double min = 0.0, max = 0.0;  // kBetween: [min, max]
  static constexpr ParamRange positive() { return {Kind::kPositive, 0.0, 0.0}; }
  static constexpr ParamRange nonNegative() { return {Kind::kNonNegative, 0.0, 0.0}; }
  static constexpr ParamRange between(double lo, double hi) { return {Kind::kBetween, lo, hi}; }
  /// Throws ConfigError("<key> = <value>: <why>") when `value` is outside (NaN always is).
  void check(std::string_view key, double value) const;
};

class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;
  /// A number with the range it may take: readers and writers treat it as a plain value, the
  /// range check (validateParams) holds it to the range.
  virtual void value(std::string_view key, double& v, const ParamRange& range) {
    (void)range;
    value(key, v);
  }
  virtual void value(std::string_view key, int& v, const ParamRange& range) {
    (void)range;
    value(key, v);
  }
  virtual void value(std::string_view key, std::uint64_t& v, const ParamRange& range) {
    (void)range;
    value(key, v);
  }
  virtual void value(std::string_view key, double& v) = 0;
  virtual void value(std::string_view key, int& v) = 0;
  virtual void value(std::string_view key, std::uint64_t& v) = 0;
  virtual void value(std::string_view key, bool& v) = 0;
  virtual void value(std::string_view key, std::string& v) = 0;
  virtual void value(std::string_view key, std::vector<double>& v) = 0;
  virtual void value(std::string_view key, std::vector<std::vector<double>>& v) = 0;
  /// A nested map: `fn` visits its fields with a visitor scoped to `key`.
  virtual void group(std::string_view key, const std::function<void(ParamVisitor&)>& fn) = 0;
  /// A list of maps. Readers set `count` from the document; writers use it as given.
  /// `fn(i, v)` visits element i.
  virtual void list(std::string_view key, std::size_t& count,
                    const std::function<void(std::size_t, ParamVisitor&)>& fn) = 0;
  /// Full dotted path of `key` under this visitor, for error messages.
  virtual std::string path(std::string_view key) const = 0;
};

template <class T>
concept ParamStruct = requires(T t, const T ct, ParamVisitor& v) {
  t.visit(v);
  ct.validate();
};

template <ParamStruct T>
void visitGroup(ParamVisitor& v, std::string_view key, T& sub) {
  v.group(key, [&sub](ParamVisitor& sv) { sub.visit(sv); });
}

template <ParamStruct T>
void visitList(ParamVisitor& v, std::string_view key, std::vector<T>& items) {
  std::size_t count = items.size();
  v.list(key, count, [&items](std::size_t i, ParamVisitor& sv) {
    if (items.size() <= i) items.resize(i + 1);
    items[i].visit(sv);
  });
  items.resize(count);
}

/// Name table of an enumeration: one per enum, next to it, shared by the parameter visitor and
/// by everything that prints the value (summaries, logs).
template <class E>
using EnumNames = std::span<const std::pair<std::string_view, E>>;

/// The enum value of `name` in its table (nullopt: not a name of it).
template <class E>
std::optional<E> enumValue(std::string_view name, EnumNames<E> names) {
  for (const auto& [n, value] : names) {
    if (n == name) return value;
  }
  return std::nullopt;
}

/// Enumerations are stored by name; an unknown name lists the accepted ones.
template <class E>
void visitEnum(ParamVisitor& v, std::string_view key, E& e, EnumNames<E> names) {
  std::string name;
  for (const auto& [n, value] : names) {
    if (value == e) name = n;
  }
  v.value(key, name);
  if (const std::optional<E> value = enumValue(name, names)) {
    e = *value;
    return;
  }
  std::ostringstream msg;
  msg << v.path(key) << " = '" << name << "': expected one of";
  for (const auto& [n, value] : names) msg << " '" << n << "'";
  throw ConfigError(msg.str());
}

template <class E>
void visitEnum(ParamVisitor& v, std::string_view key, E& e, std::initializer_list<std::pair<std::string_view, E>> names) {
  visitEnum(v, key, e, EnumNames<E>(names.begin(), names.size()));
}

/// Name of an enum value from the same table used by visitEnum.
template <class E>
std::string_view enumName(E e, EnumNames<E> names) {
  for (const auto& [n, value] : names) {
    if (value == e) return n;
  }
  return "?";
}

// Validation helpers: each throws ConfigError("<key> = <value>: <reason>").
void checkPositive(std::string_view key, double value);
void checkNonNegative(std::string_view key, double value);
void checkRange(std::string_view key, double value, double min, double max);
void checkSize(std::string_view key, std::size_t size, std::size_t expected);
void checkThat(bool condition, std::string_view key, std::string_view reason);

/// Holds every number `visit` declares with a range to it, nested groups and lists included;
/// errors name the full path.
void checkRanges(const std::function<void(ParamVisitor&)>& visit);

/// A parameter struct's ranges (as its visit() declares them) and its validate().
template <ParamStruct T>
void validateParams(const T& params) {
  T copy = params;  // visit() takes its fields by reference: the walk reads a copy
  checkRanges([&copy](ParamVisitor& v) { copy.visit(v); });
  params.validate();
}

/// A nested group's validate() (the cross-field checks; its ranges are checked with its
/// parent's), its errors prefixed with the group's key ("drone.max_...").
template <ParamStruct T>
void validateGroup(std::string_view key, const T& group) {
  try {
    group.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(key) + "." + e.what());
  }
}

}  // namespace parallax
