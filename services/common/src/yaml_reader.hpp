// The YAML readers of every configuration file (scenarios, robot models, shapes, host files):
// values checked as they are read, every problem collected as "file:line: key: what".
// Private to echelon_common.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "echelon/common/error.hpp"

namespace echelon::yaml {

// A map's value by key, or an undefined node: never throws (yaml-cpp's operator[] throws on a
// scalar, and a missing key of a const node is an invalid node that throws when asked its type).
inline YAML::Node at(const YAML::Node& n, const char* key) {
  if (!n.IsDefined() || !n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node v = n[key];
  return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
}
// Reads values out of a YAML tree, collecting every problem as "file:line: key: what".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void problem(const YAML::Node& at, const std::string& key, const std::string& what) {
    const int line = at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
    // Appended piece by piece: GCC 12 warns wrongly of an overlapping copy in ":" + to_string
    // once this is inlined (its bug 105329).
    std::string p = file_;
    if (line) p += ':' + std::to_string(line);
    problems_.push_back(p + ": " + key + ": " + what);
  }
  void problem_at(const std::string& where, const std::string& what) {
    problems_.push_back(file_ + ": " + where + ": " + what);
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  YAML::Node child(const YAML::Node& parent, const std::string& prefix, const std::string& key,
                   bool required) {
    if (!parent.IsDefined() || !parent.IsMap()) {
      if (required && parent.IsDefined()) problem(parent, join(prefix, key), "missing");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    YAML::Node n = parent[key];
    if (n.IsDefined()) return n;
    if (required) problem(parent, join(prefix, key), "missing");
    // A missing key of a const node is an invalid node that throws when asked its type: an
    // undefined one instead.
    return YAML::Node(YAML::NodeType::Undefined);
  }

  std::optional<double> number(const YAML::Node& parent, const std::string& prefix,
                               const std::string& key, bool required) {
    const YAML::Node n = child(parent, prefix, key, required);
    if (!n.IsDefined()) return std::nullopt;
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) {
        problem(n, join(prefix, key), "must be a finite number");
        return std::nullopt;
      }
      return v;
    } catch (const YAML::Exception&) {
      problem(n, join(prefix, key), "'" + scalar(n) + "' is not a number");
      return std::nullopt;
    }
  }

  double positive(const YAML::Node& parent, const std::string& prefix, const std::string& key,
                  std::optional<double> fallback = std::nullopt) {
    const auto v = number(parent, prefix, key, !fallback);
    if (!v) return fallback.value_or(1.0);
    if (*v <= 0.0) problem(parent[key], join(prefix, key), "must be > 0");
    return *v;
  }

  double non_negative(const YAML::Node& parent, const std::string& prefix, const std::string& key,
                      std::optional<double> fallback = std::nullopt) {
    const auto v = number(parent, prefix, key, !fallback);
    if (!v) return fallback.value_or(0.0);
    if (*v < 0.0) problem(parent[key], join(prefix, key), "must be >= 0");
    return *v;
  }

  // A whole number in [min, max] (an id, a seed, a count, a port): converting a double beyond
  // the type's range is undefined behaviour (found by tests/fuzz/fuzz_scenario.cpp: an id of
  // 1e66). One problem per key: a value that is no number is reported as that alone.
  std::uint64_t whole(const YAML::Node& parent, const std::string& prefix, const std::string& key,
                      double max, std::optional<std::uint64_t> fallback = std::nullopt,
                      double min = 0.0) {
    const auto v = number(parent, prefix, key, !fallback);
    if (!v) return fallback.value_or(0);
    if (*v < min || *v > max || *v != std::floor(*v)) {
      problem(at(parent, key.c_str()), join(prefix, key),
              "must be a whole number from " + std::to_string(static_cast<std::uint64_t>(min)) +
                  " to " + std::to_string(static_cast<std::uint64_t>(max)));
      return 0;
    }
    return static_cast<std::uint64_t>(*v);
  }

  double any(const YAML::Node& parent, const std::string& prefix, const std::string& key,
             std::optional<double> fallback = std::nullopt) {
    return number(parent, prefix, key, !fallback).value_or(fallback.value_or(0.0));
  }

  std::string text(const YAML::Node& parent, const std::string& prefix, const std::string& key,
                   std::optional<std::string> fallback = std::nullopt) {
    const YAML::Node n = child(parent, prefix, key, !fallback);
    if (!n.IsDefined()) return fallback.value_or("");
    if (!n.IsScalar()) {
      problem(n, join(prefix, key), "must be a string");
      return "";
    }
    return n.as<std::string>();
  }

  // An element of a list that must be a finite number ([x, y], [fx, fy]).
  std::optional<double> element(const YAML::Node& n, const std::string& key) {
    try {
      const double v = n.as<double>();
      if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {
    }
    problem(n, key, "must be a list of finite numbers");
    return std::nullopt;
  }

  bool flag(const YAML::Node& parent, const std::string& prefix, const std::string& key,
            std::optional<bool> fallback = std::nullopt) {
    const YAML::Node n = child(parent, prefix, key, !fallback);
    if (!n.IsDefined()) return fallback.value_or(false);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      problem(n, join(prefix, key), "must be true or false");
      return false;
    }
  }

  // Keys not in `known` are typos: report them rather than ignore them.
  void only(const YAML::Node& map, const std::string& prefix, std::set<std::string> known) {
    if (!map.IsDefined() || !map.IsMap()) return;
    for (const auto& kv : map) {
      const std::string k = scalar(kv.first);
      if (!known.count(k)) problem(kv.first, join(prefix, k), "unknown key");
    }
  }

  static std::string scalar(const YAML::Node& n) {
    return n.IsScalar() ? n.as<std::string>() : std::string("(not a scalar)");
  }

  bool ok() const { return problems_.empty(); }
  void throw_if_any() const {
    if (problems_.empty()) return;
    std::string m = std::to_string(problems_.size()) + " problem(s):";
    for (const auto& p : problems_) m += "\n  " + p;
    throw InputError(m);
  }

 private:
  std::string file_;
  std::vector<std::string> problems_;
};

// yaml-cpp keeps both entries of a key written twice and answers lookups with the first: a
// second value would be silently ignored. Lists every such key.
void find_duplicate_keys(const YAML::Node& n, const std::string& prefix, Reader& r);

// Every configuration file is a YAML mapping of keys, without a key given twice.
YAML::Node load_yaml(const std::string& path);

}  // namespace echelon::yaml
