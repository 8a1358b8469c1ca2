// Parameter structs declare their configuration keys once, in a member template
//
//   template <class Fields> void fields(Fields& f) {
//     f.positive("max_speed_mps", max_speed_mps);
//     f.probability("loss", loss);
//   }
//
// one call per key, naming the key (its unit is its suffix: docs/conventions.md), the field
// and the range it must be in. The struct's initial value is the key's default. Three visitors
// walk those declarations: FieldReader reads and checks one YAML map, FieldWriter writes the
// values back (the resolved scenario states every value a run used), FieldLister lists key,
// range and default for `echelon keys` and docs/scenario-keys.md. Cross-key checks (a minimum
// not above its maximum) stay with the code that reads the section.
// Private to echelon_common.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "yaml_reader.hpp"

namespace echelon::yaml {

// A number as short as it can be written and still read back to the same bits: 100000, 0.02,
// 1.0e-300 (an exponent only where the digits would be many, always with a point, which YAML
// 1.1 readers such as PyYAML need to take it for a number).
inline std::string round_trip(double v) {
  char buf[400];
  const std::to_chars_result fixed =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (fixed.ec == std::errc() && fixed.ptr - buf <= 24) return std::string(buf, fixed.ptr);
  const std::to_chars_result sci =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string s(buf, sci.ptr);
  if (s.find('.') == std::string::npos && s.find('e') != std::string::npos)
    s.insert(s.find('e'), ".0");
  return s;
}

// How a section treats a key it does not give.
enum class Absent {
  kKeepsDefault,  // the field keeps its value (the struct's default, or what the caller set)
  kMissing,       // every key must be given (a robot model, the controllers' gains)
};

// Reads a struct's declared keys from one YAML map (which may be undefined: then every key
// keeps its default, or is reported missing), and reports keys nobody declared.
class FieldReader {
 public:
  FieldReader(Reader& r, YAML::Node map, std::string prefix, Absent absent)
      : r_(r), map_(std::move(map)), prefix_(std::move(prefix)), absent_(absent) {
    // A section given as a number or a list: reported, then read as if absent (an empty
    // `section:` is absent too).
    if (map_.IsDefined() && !map_.IsNull() && !map_.IsMap()) {
      r_.problem(map_, prefix_, "must be a map of keys");
      map_.reset(YAML::Node(YAML::NodeType::Undefined));  // (assigning would write the tree)
    }
  }

  void positive(const char* key, double& f, bool optional = false) {
    f = r_.positive(map_, prefix_, note(key), fallback(f, optional));
  }
  void non_negative(const char* key, double& f, bool optional = false) {
    f = r_.non_negative(map_, prefix_, note(key), fallback(f, optional));
  }
  void any(const char* key, double& f, bool optional = false) {
    f = r_.any(map_, prefix_, note(key), fallback(f, optional));
  }
  void probability(const char* key, double& f, bool optional = false) {
    non_negative(key, f, optional);
    if (f > 1.0)
      r_.problem(at(map_, key), Reader::join(prefix_, key), "is a probability: at most 1");
  }
  // In (0, 1]: a gain or a share.
  void fraction(const char* key, double& f, bool optional = false) {
    positive(key, f, optional);
    if (f > 1.0) r_.problem(at(map_, key), Reader::join(prefix_, key), "must be at most 1");
  }
  void between(const char* key, double& f, double lo, double hi, const char* unit,
               bool optional = false) {
    any(key, f, optional);
    if (f < lo || f > hi)
      r_.problem(at(map_, key), Reader::join(prefix_, key),
                 "must be from " + round_trip(lo) + " to " + round_trip(hi) + " " + unit);
  }
  template <class Int>
  void whole(const char* key, Int& f, Int lo, Int hi, bool optional = false) {
    const auto max = static_cast<double>(hi), min = static_cast<double>(lo);
    if (required(optional))
      f = static_cast<Int>(r_.whole(map_, prefix_, note(key), max, std::nullopt, min));
    else
      f = static_cast<Int>(
          r_.whole(map_, prefix_, note(key), max, static_cast<std::uint64_t>(f), min));
  }
  void flag(const char* key, bool& f, bool optional = false) {
    f = r_.flag(map_, prefix_, note(key),
                required(optional) ? std::nullopt : std::optional<bool>(f));
  }
  // A word out of a list: a std::string field, or an enum with its words.
  void one_of(const char* key, std::string& f, std::initializer_list<const char*> words,
              bool optional = false) {
    const std::string v = read_text(key, f, optional);
    for (const char* w : words)
      if (v == w) {
        f = v;
        return;
      }
    if (!v.empty()) r_.problem(at(map_, key), Reader::join(prefix_, key), "must be " + list(words));
  }
  template <class E>
  void one_of(const char* key, E& f, std::initializer_list<std::pair<const char*, E>> words,
              bool optional = false) {
    std::string current;
    for (const auto& [w, e] : words)
      if (e == f) current = w;
    const std::string v = read_text(key, current, optional);
    std::vector<const char*> names;
    for (const auto& [w, e] : words) {
      names.push_back(w);
      if (v == w) {
        f = e;
        return;
      }
    }
    if (!v.empty()) r_.problem(at(map_, key), Reader::join(prefix_, key), "must be " + list(names));
  }

  void text(const char* key, std::string& f, bool optional = false) {
    f = read_text(key, f, optional);
  }
  // A map of its own under `key` (missing it is reported when its keys must be given).
  template <class T>
  void section(const char* key, T& s, Absent absent = Absent::kKeepsDefault) {
    const YAML::Node n = r_.child(map_, prefix_, note(key), absent == Absent::kMissing);
    FieldReader inner(r_, n, Reader::join(prefix_, key), absent);
    s.fields(inner);
    inner.only();
  }
  // The keys declared after this keep their defaults when absent.
  void optional_from_here() { absent_ = Absent::kKeepsDefault; }

  // Keys the section has besides the declared ones (read by hand), then any other is reported.
  void only(std::initializer_list<const char*> more = {}) {
    std::set<std::string> known(keys_.begin(), keys_.end());
    known.insert(more.begin(), more.end());
    r_.only(map_, prefix_, known);
  }

 private:
  const char* note(const char* key) {
    keys_.push_back(key);
    return key;
  }
  // Whether the key must be given: every key of a kMissing section but the optional ones.
  bool required(bool optional) const { return absent_ == Absent::kMissing && !optional; }
  std::optional<double> fallback(double f, bool optional) const {
    if (required(optional)) return std::nullopt;
    return f;
  }
  std::string read_text(const char* key, const std::string& current, bool optional) {
    return r_.text(map_, prefix_, note(key),
                   required(optional) ? std::nullopt : std::optional<std::string>(current));
  }
  template <class Words>
  static std::string list(const Words& words) {
    std::string s;
    std::size_t i = 0, n = std::size(words);
    for (const char* w : words)
      s += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(w), ++i;
    return s;
  }

  Reader& r_;
  YAML::Node map_;
  std::string prefix_;
  Absent absent_;
  std::vector<std::string> keys_;
};

// Writes a struct's declared keys and their values into a YAML map.
class FieldWriter {
 public:
  explicit FieldWriter(YAML::Node map) : map_(std::move(map)) {}

  void positive(const char* key, const double& f, bool = false) { number(key, f); }
  void non_negative(const char* key, const double& f, bool = false) { number(key, f); }
  void any(const char* key, const double& f, bool = false) { number(key, f); }
  void probability(const char* key, const double& f, bool = false) { number(key, f); }
  void fraction(const char* key, const double& f, bool = false) { number(key, f); }
  void between(const char* key, const double& f, double, double, const char*, bool = false) {
    number(key, f);
  }
  template <class Int>
  void whole(const char* key, const Int& f, Int, Int, bool = false) {
    map_[key] = std::to_string(f);
  }
  void flag(const char* key, const bool& f, bool = false) { map_[key] = f; }
  void one_of(const char* key, const std::string& f, std::initializer_list<const char*>,
              bool = false) {
    map_[key] = f;
  }
  template <class E>
  void one_of(const char* key, const E& f, std::initializer_list<std::pair<const char*, E>> words,
              bool = false) {
    for (const auto& [w, e] : words)
      if (e == f) map_[key] = std::string(w);
  }
  void text(const char* key, const std::string& f, bool = false) { map_[key] = f; }
  template <class T>
  void section(const char* key, T& s, Absent = Absent::kKeepsDefault) {
    FieldWriter inner(map_[key]);
    s.fields(inner);
  }
  void optional_from_here() {}

 private:
  void number(const char* key, double v) { map_[key] = round_trip(v); }
  YAML::Node map_;
};

// One row of `echelon keys`: a key as a scenario spells it, what it must be, and its default.
struct KeyRow {
  std::string key;
  std::string range;
  std::string fallback;  // "" when the key must be given
};

// Lists a struct's declared keys under a prefix, with their defaults.
class FieldLister {
 public:
  FieldLister(std::vector<KeyRow>& rows, std::string prefix, Absent absent)
      : rows_(rows), prefix_(std::move(prefix)), absent_(absent) {}

  void positive(const char* key, const double& f, bool optional = false) {
    row(key, "> 0", round_trip(f), optional);
  }
  void non_negative(const char* key, const double& f, bool optional = false) {
    row(key, ">= 0", round_trip(f), optional);
  }
  void any(const char* key, const double& f, bool optional = false) {
    row(key, "a number", round_trip(f), optional);
  }
  void probability(const char* key, const double& f, bool optional = false) {
    row(key, "[0, 1]", round_trip(f), optional);
  }
  void fraction(const char* key, const double& f, bool optional = false) {
    row(key, "(0, 1]", round_trip(f), optional);
  }
  void between(const char* key, const double& f, double lo, double hi, const char*,
               bool optional = false) {
    row(key, "[" + round_trip(lo) + ", " + round_trip(hi) + "]", round_trip(f), optional);
  }
  template <class Int>
  void whole(const char* key, const Int& f, Int lo, Int hi, bool optional = false) {
    row(key, "whole, " + std::to_string(lo) + " to " + std::to_string(hi), std::to_string(f),
        optional);
  }
  void flag(const char* key, const bool& f, bool optional = false) {
    row(key, "true or false", f ? "true" : "false", optional);
  }
  void one_of(const char* key, const std::string& f, std::initializer_list<const char*> words,
              bool optional = false) {
    std::string range;
    for (const char* w : words) range += (range.empty() ? "" : ", ") + std::string(w);
    row(key, range, f, optional);
  }
  template <class E>
  void one_of(const char* key, const E& f, std::initializer_list<std::pair<const char*, E>> words,
              bool optional = false) {
    std::string range, current;
    for (const auto& [w, e] : words) {
      range += (range.empty() ? "" : ", ") + std::string(w);
      if (e == f) current = w;
    }
    row(key, range, current, optional);
  }
  void text(const char* key, const std::string& f, bool optional = false) {
    row(key, "text", f, optional);
  }
  template <class T>
  void section(const char* key, T& s, Absent absent = Absent::kKeepsDefault) {
    FieldLister inner(rows_, Reader::join(prefix_, key), absent);
    s.fields(inner);
  }
  void optional_from_here() { absent_ = Absent::kKeepsDefault; }

 private:
  void row(const char* key, std::string range, std::string value, bool optional) {
    const bool given = absent_ == Absent::kMissing && !optional;
    rows_.push_back({Reader::join(prefix_, key), std::move(range), given ? "" : std::move(value)});
  }
  std::vector<KeyRow>& rows_;
  std::string prefix_;
  Absent absent_;
};

// Writes `fields` into a map of the resolved scenario.
template <class T>
void write_fields(YAML::Node map, T& fields) {
  FieldWriter writer(std::move(map));
  fields.fields(writer);
}

// Reads `fields` of a section, then reports its unknown keys (`more`: read by hand).
template <class T>
void read_fields(Reader& r, const YAML::Node& map, const std::string& prefix, Absent absent,
                 T& fields, std::initializer_list<const char*> more = {}) {
  FieldReader reader(r, map, prefix, absent);
  fields.fields(reader);
  reader.only(more);
}

}  // namespace echelon::yaml
