#include "echelon/common/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "echelon/channels/ns3_channel.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "yaml_reader.hpp"

namespace echelon {

namespace fs = std::filesystem;

namespace {
constexpr double kMaxRobotId = 2147483647.0;  // robot ids are 32-bit keys on the wire

using yaml::at;
using yaml::load_yaml;
using yaml::Reader;

constexpr double kDeg = M_PI / 180.0;

fs::path relative_to(const std::string& file, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p : fs::path(file).parent_path() / p;
}

sim::RobotParams read_robot(Reader& r, const YAML::Node& n, const std::string& prefix,
                            sim::ModelVariant& variant, formation::Footprint* footprint = nullptr,
                            sim::WatchdogParams* watchdog = nullptr) {
  r.only(
      n, prefix,
      {"half_track_m", "com_offset_m", "platform_mass_kg", "wheel_mass_kg", "platform_inertia_kgm2",
       "wheel_spin_inertia_kgm2", "wheel_yaw_inertia_kgm2", "wheel_radius_m", "max_torque_nm",
       "wheel_viscous_nms", "model", "footprint_length_m", "footprint_width_m", "watchdog"});
  if (footprint) {
    footprint->length_m = r.positive(n, prefix, "footprint_length_m", footprint->length_m);
    footprint->width_m = r.positive(n, prefix, "footprint_width_m", footprint->width_m);
  }
  if (watchdog) {  // the motor drivers' command watchdog (docs/dynamics.md)
    const std::string wp = Reader::join(prefix, "watchdog");
    const YAML::Node w = r.child(n, prefix, "watchdog", false);
    r.only(w, wp, {"timeout_s", "deceleration_mps2", "settle_speed_mps"});
    watchdog->timeout_s = r.positive(w, wp, "timeout_s", watchdog->timeout_s);
    watchdog->deceleration_mps2 =
        r.positive(w, wp, "deceleration_mps2", watchdog->deceleration_mps2);
    watchdog->settle_speed_mps = r.positive(w, wp, "settle_speed_mps", watchdog->settle_speed_mps);
  }
  sim::RobotParams p{};
  p.half_track_m = r.positive(n, prefix, "half_track_m");
  p.com_offset_m = r.non_negative(n, prefix, "com_offset_m");
  p.platform_mass_kg = r.positive(n, prefix, "platform_mass_kg");
  p.wheel_mass_kg = r.non_negative(n, prefix, "wheel_mass_kg");
  p.platform_inertia_kgm2 = r.positive(n, prefix, "platform_inertia_kgm2");
  p.wheel_spin_inertia_kgm2 = r.non_negative(n, prefix, "wheel_spin_inertia_kgm2");
  p.wheel_yaw_inertia_kgm2 = r.non_negative(n, prefix, "wheel_yaw_inertia_kgm2");
  p.wheel_radius_m = r.positive(n, prefix, "wheel_radius_m");
  p.max_torque_nm = r.positive(n, prefix, "max_torque_nm");
  p.wheel_viscous_nms = r.non_negative(n, prefix, "wheel_viscous_nms", 0.0);
  const std::string model = r.text(n, prefix, "model", std::string("first-principles"));
  try {
    variant = sim::parse_model_variant(model);
  } catch (const std::invalid_argument& e) {
    r.problem(at(n, "model"), Reader::join(prefix, "model"), e.what());
  }
  return p;
}

// `pattern: {kind, spacing_m, columns (grid), angle_deg (vee)}`: slots for any fleet.
formation::Pattern read_pattern(Reader& r, const YAML::Node& n) {
  using Kind = formation::Pattern::Kind;
  static const std::map<std::string, Kind> kinds = {{"grid", Kind::kGrid},
                                                    {"vee", Kind::kVee},
                                                    {"column", Kind::kColumn},
                                                    {"chain", Kind::kChain},
                                                    {"line", Kind::kLine}};
  formation::Pattern p;
  const std::string kind = r.text(n, "pattern", "kind");
  const auto it = kinds.find(kind);
  if (it == kinds.end() && !kind.empty())
    r.problem(at(n, "kind"), "pattern.kind",
              "'" + kind + "' is not grid, vee, column, chain or line");
  if (it == kinds.end()) return p;  // which keys belong depends on the kind
  p.kind = it->second;
  r.only(n, "pattern",
         p.kind == Kind::kGrid  ? std::set<std::string>{"kind", "spacing_m", "columns"}
         : p.kind == Kind::kVee ? std::set<std::string>{"kind", "spacing_m", "angle_deg"}
                                : std::set<std::string>{"kind", "spacing_m"});
  p.spacing_m = r.positive(n, "pattern", "spacing_m");
  if (p.kind == Kind::kGrid)
    p.columns = static_cast<std::uint32_t>(r.whole(n, "pattern", "columns", 1000, std::nullopt, 1));
  if (p.kind == Kind::kVee) {
    const auto deg = r.number(n, "pattern", "angle_deg", true);
    // An arm ahead of the leader or straight behind it would run through the other.
    if (deg && (*deg <= 90.0 || *deg >= 180.0))
      r.problem(at(n, "angle_deg"), "pattern.angle_deg",
                "must be between 90 and 180 (exclusive): the arms open backward");
    p.angle_rad = deg.value_or(135.0) * kDeg;
  }
  return p;
}

formation::Shape read_shape(Reader& r, const YAML::Node& n) {
  formation::Shape s;
  r.only(n, "", {"name", "description", "slots", "pattern"});
  s.name = r.text(n, "", "name");
  s.description = r.text(n, "", "description", std::string());
  const YAML::Node pattern = at(n, "pattern");
  if (pattern.IsDefined()) {
    if (at(n, "slots").IsDefined())
      r.problem(pattern, "pattern", "a shape has slots or a pattern, not both");
    if (!pattern.IsMap())
      r.problem(pattern, "pattern", "must be a map");
    else
      s.pattern = read_pattern(r, pattern);
    return s;
  }
  const YAML::Node slots = r.child(n, "", "slots", true);
  if (slots.IsDefined() && !slots.IsSequence()) r.problem(slots, "slots", "must be a list");
  if (slots.IsDefined() && slots.IsSequence()) {
    if (slots.size() == 0) r.problem(slots, "slots", "needs at least one slot");
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const std::string prefix = "slots[" + std::to_string(i) + "]";
      const YAML::Node slot = slots[i];
      r.only(slot, prefix, {"reference", "distance_m", "angle_deg"});
      formation::Slot out;
      const std::string ref = r.text(slot, prefix, "reference");
      if (ref == "previous")
        out.reference = formation::Slot::Reference::kPrevious;
      else if (ref != "leader" && !ref.empty())
        r.problem(at(slot, "reference"), prefix + ".reference", "must be 'leader' or 'previous'");
      out.distance_m = r.positive(slot, prefix, "distance_m");
      out.angle_rad = r.any(slot, prefix, "angle_deg") * kDeg;
      s.slots.push_back(out);
    }
  }
  return s;
}

control::GeometrySpec read_geometry(Reader& r, const YAML::Node& g, const std::string& prefix) {
  control::GeometrySpec spec;
  using K = control::GeometrySpec::Kind;
  const std::string kind = r.text(g, prefix, "kind");
  spec.x_m = r.any(g, prefix, "x_m", 0.0);
  spec.y_m = r.any(g, prefix, "y_m", 0.0);
  spec.heading_rad = r.any(g, prefix, "heading_deg", 0.0) * kDeg;
  if (kind == "line") {
    r.only(g, prefix, {"kind", "x_m", "y_m", "heading_deg", "length_m"});
    spec.kind = K::kLine;
    spec.length_m = r.positive(g, prefix, "length_m");
  } else if (kind == "circle") {
    r.only(g, prefix, {"kind", "x_m", "y_m", "heading_deg", "radius_m"});
    spec.kind = K::kCircle;
    spec.radius_m = r.any(g, prefix, "radius_m");
    if (spec.radius_m == 0.0)
      r.problem(at(g, "radius_m"), prefix + ".radius_m", "must be non-zero (> 0 turns left)");
  } else if (kind == "lemniscate") {
    r.only(g, prefix, {"kind", "x_m", "y_m", "heading_deg", "amplitude_m"});
    spec.kind = K::kLemniscate;
    spec.amplitude_m = r.positive(g, prefix, "amplitude_m");
  } else if (kind == "sine") {
    r.only(g, prefix,
           {"kind", "x_m", "y_m", "heading_deg", "amplitude_m", "wavelength_m", "length_m"});
    spec.kind = K::kSine;
    spec.amplitude_m = r.positive(g, prefix, "amplitude_m");
    spec.wavelength_m = r.positive(g, prefix, "wavelength_m");
    spec.length_m = r.positive(g, prefix, "length_m");
  } else if (kind == "polyline") {
    r.only(g, prefix, {"kind", "x_m", "y_m", "heading_deg", "points", "fillet_radius_m"});
    spec.kind = K::kPolyline;
    spec.radius_m = r.non_negative(g, prefix, "fillet_radius_m", 0.0);
    const YAML::Node pts = r.child(g, prefix, "points", true);
    if (pts.IsDefined() && pts.IsSequence()) {
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (!pts[i].IsSequence() || pts[i].size() != 2) {
          r.problem(pts[i], prefix + ".points[" + std::to_string(i) + "]", "must be [x, y]");
          continue;
        }
        const std::string key = prefix + ".points[" + std::to_string(i) + "]";
        const auto x = r.element(pts[i][0], key), y = r.element(pts[i][1], key);
        if (x && y) spec.points.emplace_back(*x, *y);
      }
    } else if (pts.IsDefined()) {
      r.problem(pts, prefix + ".points", "must be a list of [x, y]");
    }
  } else if (!kind.empty()) {
    r.problem(at(g, "kind"), prefix + ".kind",
              "unknown path '" + kind + "' (line, circle, lemniscate, sine, polyline)");
  }
  return spec;
}

control::SpeedProfile read_speed(Reader& r, const YAML::Node& n, const std::string& prefix) {
  control::SpeedProfile p;
  if (!n.IsDefined() || !n.IsSequence() || n.size() == 0) {
    r.problem(n, prefix, "must be a list of [t_s, v_mps] knots");
    return p;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = prefix + "[" + std::to_string(i) + "]";
    try {
      if (!n[i].IsSequence() || n[i].size() != 2) throw YAML::Exception({}, "");
      const double t = n[i][0].as<double>(), v = n[i][1].as<double>();
      if (!p.knots.empty() && t <= p.knots.back().first)
        r.problem(n[i], key, "knot times must increase");
      p.knots.emplace_back(t, v);
    } catch (const YAML::Exception&) {
      r.problem(n[i], key, "must be [t_s, v_mps]");
    }
  }
  return p;
}

struct ClosestSlots {
  double distance_m;
  std::string what;  // "slots 1 and 2", "the leader and slot 1" (1-based)
};
// The closest two of the leader and these slots, placed in the leader's frame.
std::optional<ClosestSlots> closest_slots(const std::vector<formation::Slot>& slots) {
  std::vector<std::pair<double, double>> placed = {{0.0, 0.0}};  // the leader first
  for (const formation::Slot& s : slots) {
    const auto base = s.reference == formation::Slot::Reference::kPrevious && placed.size() > 1
                          ? placed.back()
                          : placed.front();
    placed.push_back({base.first + s.distance_m * std::cos(s.angle_rad),
                      base.second + s.distance_m * std::sin(s.angle_rad)});
  }
  std::optional<ClosestSlots> best;
  const auto name = [](std::size_t i) {
    return i == 0 ? std::string("the leader") : "slot " + std::to_string(i);
  };
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      const double d =
          std::hypot(placed[i].first - placed[j].first, placed[i].second - placed[j].second);
      if (!best || d < best->distance_m) best = ClosestSlots{d, name(i) + " and " + name(j)};
    }
  return best;
}

// A number as a person writes it (1.5, not 1.500000).
std::string shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void emit_double_precision(YAML::Emitter& out) {
  out.SetDoublePrecision(17);  // a resolved scenario must reload to the same bits
  out.SetFloatPrecision(9);
}

}  // namespace

formation::Shape load_shape(const std::string& path) {
  const YAML::Node n = load_yaml(path);
  Reader r(path);
  formation::Shape s = read_shape(r, n);
  r.throw_if_any();
  return s;
}

std::map<std::string, formation::Shape> load_shapes(const std::string& folder) {
  std::map<std::string, formation::Shape> shapes;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": not a folder of formation files");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    formation::Shape s = load_shape(f.string());
    if (shapes.count(s.name))
      throw InputError(f.string() + ": name: formation '" + s.name + "' is defined twice");
    shapes[s.name] = s;
  }
  return shapes;
}

sim::RobotModel load_robot_model(const std::string& path) {
  const YAML::Node n = load_yaml(path);
  Reader r(path);
  sim::ModelVariant variant = sim::ModelVariant::kFirstPrinciples;
  const sim::RobotParams p = read_robot(r, n, "", variant);
  r.throw_if_any();
  return sim::RobotModel(p, variant);
}

namespace {
Scenario load_checked(const std::string& path, std::optional<std::uint64_t> seed);
}  // namespace

std::optional<std::string> too_large_for_dds(const Scenario& sc) {
  const std::size_t robots = sc.run.robots.size();
  if (robots > dds::kMaxWorldRobots)
    return std::to_string(robots) + " robots: a world sample over DDS holds at most " +
           std::to_string(dds::kMaxWorldRobots) + " (idl/echelon.idl); run it --in-process";
  if (robots > dds::kMaxPlanAssignments + 1)
    return std::to_string(robots - 1) + " followers: a formation plan over DDS holds at most " +
           std::to_string(dds::kMaxPlanAssignments) + " (idl/echelon.idl); run it --in-process";
  return std::nullopt;
}

Scenario load_scenario(const std::string& path, std::optional<std::uint64_t> seed) {
  try {
    return load_checked(path, seed);
  } catch (const YAML::Exception& e) {
    // Every value is checked where it is read; this is the net under a case that is not (the
    // fuzz target tests/fuzz/fuzz_scenario.cpp takes this message for a finding).
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg + " (" +
                     std::string(kUncheckedYaml) + ")");
  }
}

namespace {
// The pose sample on the air above UDP: its RTPS message (header 20 bytes, INFO_TS 12, the
// DATA submessage's header 24 and its key hash in inline QoS 24) with the serialized RobotPose
// (4 + 224; tests/common checks it against the generated type).
constexpr std::uint32_t kPoseOnAirBytes = 20 + 12 + 24 + 24 + 4 + 224;

// network.radio (network.model: ns3): the radio every robot has and the channel between them.
void read_radio(Reader& r, const YAML::Node& net, Scenario& sc) {
  formation::RadioSpec radio;
  const YAML::Node rn = r.child(net, "network", "radio", false);
  const std::string pre = "network.radio";
  r.only(rn, pre,
         {"standard", "rate_mbps", "tx_power_dbm", "propagation", "exponent", "reference_loss_db",
          "nakagami_m", "send_spread_ms", "pose_rate_hz"});
  if (rn.IsDefined()) {
    radio.standard = r.text(rn, pre, "standard", radio.standard);
    if (radio.standard != "80211a" && radio.standard != "80211g")
      r.problem(at(rn, "standard"), pre + ".standard", "must be 80211a or 80211g");
    radio.rate_mbps = r.positive(rn, pre, "rate_mbps", radio.rate_mbps);
    bool ofdm = false;
    for (double rate : {6.0, 9.0, 12.0, 18.0, 24.0, 36.0, 48.0, 54.0})
      ofdm = ofdm || rate == radio.rate_mbps;
    if (!ofdm)
      r.problem(at(rn, "rate_mbps"), pre + ".rate_mbps",
                "must be an OFDM rate: 6, 9, 12, 18, 24, 36, 48 or 54");
    radio.tx_power_dbm = r.any(rn, pre, "tx_power_dbm", radio.tx_power_dbm);
    if (radio.tx_power_dbm < -30.0 || radio.tx_power_dbm > 30.0)
      r.problem(at(rn, "tx_power_dbm"), pre + ".tx_power_dbm", "must be from -30 to 30 dBm");
    radio.propagation = r.text(rn, pre, "propagation", radio.propagation);
    if (radio.propagation != "log-distance" && radio.propagation != "friis")
      r.problem(at(rn, "propagation"), pre + ".propagation", "must be log-distance or friis");
    radio.exponent = r.positive(rn, pre, "exponent", radio.exponent);
    radio.reference_loss_db = r.non_negative(rn, pre, "reference_loss_db", radio.reference_loss_db);
    radio.nakagami_m = r.non_negative(rn, pre, "nakagami_m", radio.nakagami_m);
    if (radio.nakagami_m > 0.0 && radio.nakagami_m < 0.5)
      r.problem(at(rn, "nakagami_m"), pre + ".nakagami_m", "must be 0 (no fading) or at least 0.5");
    radio.send_spread_ms = r.non_negative(rn, pre, "send_spread_ms", radio.send_spread_ms);
    if (radio.send_spread_ms * 1e-3 > sc.run.control_period_s * (1 + 1e-9))
      r.problem(at(rn, "send_spread_ms"), pre + ".send_spread_ms",
                "must be at most the control period");
    // A whole number of control periods between two poses on the air.
    const double control_hz = 1.0 / sc.run.control_period_s;
    const double rate = r.positive(rn, pre, "pose_rate_hz", control_hz);
    const double every = control_hz / rate;
    if (rate > control_hz * (1 + 1e-9) || std::abs(every - std::round(every)) > 1e-6)
      r.problem(at(rn, "pose_rate_hz"), pre + ".pose_rate_hz",
                "must be the control rate (" + std::to_string(control_hz) +
                    " Hz) divided by a whole number");
    else
      radio.pose_every_ticks = static_cast<std::uint32_t>(std::llround(every));
  }
  radio.payload_bytes = kPoseOnAirBytes;
  sc.run.network.radio = radio;
  sc.run.make_channel = channels::ns3_channel_factory();
}

Scenario load_checked(const std::string& path, std::optional<std::uint64_t> seed) {
  YAML::Node root = load_yaml(path);
  Reader r(path);
  Scenario sc;
  sc.file = path;
  r.only(root, "",
         {"name", "description", "duration_s", "seed", "timing", "robot_model", "controllers",
          "formation", "leader", "followers", "initial_poses", "link", "network", "disturbances",
          "metrics", "faults", "safety"});
  sc.name = r.text(root, "", "name");
  sc.description = r.text(root, "", "description", std::string());
  sc.run.duration_s = r.positive(root, "", "duration_s");
  // A day: every run keeps its rows (about 130 bytes a robot a tick) until it writes them.
  constexpr double kMaxDuration = 86400.0;
  if (sc.run.duration_s > kMaxDuration)
    r.problem(at(root, "duration_s"), "duration_s",
              "at most " + std::to_string(static_cast<int>(kMaxDuration)) + " s (a day)");
  sc.seed = r.whole(root, "", "seed", 9007199254740992.0);  // 2^53: every whole double below it
  if (seed) sc.seed = *seed;

  // Timing.
  const YAML::Node timing = r.child(root, "", "timing", true);
  r.only(timing, "timing",
         {"mode", "control_period_s", "physics_substeps", "torque_profile", "realtime_factor",
          "torque_lifespan_s"});
  const std::string mode = r.text(timing, "timing", "mode");
  if (mode == "realtime")
    sc.mode = TimingMode::kRealtime;
  else if (mode != "lockstep" && !mode.empty())
    r.problem(at(timing, "mode"), "timing.mode", "must be lockstep or realtime");
  sc.run.control_period_s = r.positive(timing, "timing", "control_period_s");
  // At most 10000 integration steps a control period (a 0.02 s period: 2 us steps).
  sc.run.physics_substeps =
      static_cast<int>(r.whole(timing, "timing", "physics_substeps", 10000.0));
  if (sc.run.physics_substeps == 0 && at(timing, "physics_substeps").IsDefined())
    r.problem(at(timing, "physics_substeps"), "timing.physics_substeps", "must be > 0");
  const std::string profile = r.text(timing, "timing", "torque_profile", std::string("held"));
  if (profile == "linear")
    sc.run.torque_profile = sim::TorqueProfile::kLinear;
  else if (profile != "held")
    r.problem(at(timing, "torque_profile"), "timing.torque_profile", "must be held or linear");
  // Real time: sim seconds per wall second (1 by default). Lockstep: an optional ceiling on
  // the speed (0, the default, runs as fast as the machine allows).
  sc.realtime_factor = r.non_negative(timing, "timing", "realtime_factor",
                                      sc.mode == TimingMode::kRealtime ? 1.0 : 0.0);
  if (sc.mode == TimingMode::kRealtime && sc.realtime_factor == 0.0)
    r.problem(at(timing, "realtime_factor"), "timing.realtime_factor", "must be > 0 in real time");
  sc.torque_lifespan_s = r.positive(timing, "timing", "torque_lifespan_s", 0.1);

  // The robot model (a file, or inline in a resolved scenario).
  sim::ModelVariant variant = sim::ModelVariant::kFirstPrinciples;
  sim::RobotParams params = sim::RobotParams::table1();
  sim::WatchdogParams watchdog;
  YAML::Node robot_node = r.child(root, "", "robot_model", true);
  if (robot_node.IsDefined() && robot_node.IsScalar()) {
    const std::string file = relative_to(path, robot_node.as<std::string>()).string();
    try {
      robot_node = load_yaml(file);
      Reader rr(file);
      params = read_robot(rr, robot_node, "", variant, &sc.metrics.footprint, &watchdog);
      rr.throw_if_any();
    } catch (const InputError& e) {
      r.problem(at(root, "robot_model"), "robot_model", e.what());
    }
  } else if (robot_node.IsDefined() && robot_node.IsMap()) {
    params = read_robot(r, robot_node, "robot_model", variant, &sc.metrics.footprint, &watchdog);
  }

  // Controllers (a file, or inline).
  YAML::Node ctrl = r.child(root, "", "controllers", true);
  std::string ctrl_file = path;
  if (ctrl.IsDefined() && ctrl.IsScalar()) {
    ctrl_file = relative_to(path, ctrl.as<std::string>()).string();
    try {
      ctrl = load_yaml(ctrl_file);
    } catch (const InputError& e) {
      r.problem(at(root, "controllers"), "controllers", e.what());
      ctrl = YAML::Node();
    }
  }
  Reader cr(ctrl_file);
  const std::string cp = ctrl_file == path ? "controllers" : "";
  cr.only(ctrl, cp,
          {"rules_dir", "follower", "kinematic", "desai", "tracker", "velocity_loop", "chain",
           "transition"});
  const std::string rules_dir =
      fs::absolute(relative_to(ctrl_file, cr.text(ctrl, cp, "rules_dir"))).lexically_normal();
  auto sub = [&](const char* key) { return cr.child(ctrl, cp, key, true); };
  auto pre = [&](const char* key) { return Reader::join(cp, key); };
  const YAML::Node chain_node = sub("chain");
  cr.only(chain_node, pre("chain"), {"trust_error_m", "ignore_error_m"});
  const formation::ChainParams chain{cr.non_negative(chain_node, pre("chain"), "trust_error_m"),
                                     cr.positive(chain_node, pre("chain"), "ignore_error_m")};
  if (chain.ignore_error_m <= chain.trust_error_m)
    cr.problem(at(chain_node, "ignore_error_m"), Reader::join(pre("chain"), "ignore_error_m"),
               "must be larger than trust_error_m");
  // Planned transitions (used by scenarios that ask for them): the defaults stand for absent keys.
  formation::TransitionParams transition;
  transition.footprint = sc.metrics.footprint;
  {
    const YAML::Node tn = cr.child(ctrl, cp, "transition", false);
    const std::string tp = pre("transition");
    cr.only(tn, tp,
            {"max_speed_mps", "max_accel_mps2", "brake_mps2", "max_yaw_rate_radps",
             "max_yaw_accel_radps2", "merge_time_s", "clearance_m", "min_clearance_m", "at_slot_m",
             "at_slot_heading_rad", "grid_s", "horizon_s", "check_step_s", "replan_error_m",
             "replan_interval_s", "input_timeout_s"});
    for (auto [key, value] :
         {std::pair{"max_speed_mps", &transition.max_speed_mps},
          std::pair{"max_accel_mps2", &transition.max_accel_mps2},
          std::pair{"brake_mps2", &transition.brake_mps2},
          std::pair{"max_yaw_rate_radps", &transition.max_yaw_rate_radps},
          std::pair{"max_yaw_accel_radps2", &transition.max_yaw_accel_radps2},
          std::pair{"merge_time_s", &transition.merge_time_s},
          std::pair{"at_slot_m", &transition.at_slot_m},
          std::pair{"at_slot_heading_rad", &transition.at_slot_heading_rad},
          std::pair{"grid_s", &transition.grid_s}, std::pair{"horizon_s", &transition.horizon_s},
          std::pair{"check_step_s", &transition.check_step_s},
          std::pair{"replan_error_m", &transition.replan_error_m},
          std::pair{"replan_interval_s", &transition.replan_interval_s},
          std::pair{"input_timeout_s", &transition.input_timeout_s}})
      *value = cr.positive(tn, tp, key, *value);
    transition.clearance_m = cr.non_negative(tn, tp, "clearance_m", transition.clearance_m);
    transition.min_clearance_m =
        cr.non_negative(tn, tp, "min_clearance_m", transition.min_clearance_m);
    if (tn.IsMap() && tn["min_clearance_m"] && transition.min_clearance_m > transition.clearance_m)
      cr.problem(at(tn, "min_clearance_m"), Reader::join(tp, "min_clearance_m"),
                 "must not be larger than clearance_m");
  }
  const YAML::Node fo = sub("follower"), ki = sub("kinematic"), de = sub("desai"),
                   tr = sub("tracker"), vl = sub("velocity_loop");
  std::shared_ptr<const control::FollowerRules> follower_rules;
  std::shared_ptr<const control::KinematicRules> kinematic_rules;
  try {
    follower_rules =
        std::make_shared<control::FollowerRules>(control::FollowerRules::load(rules_dir));
    kinematic_rules =
        std::make_shared<control::KinematicRules>(control::KinematicRules::load(rules_dir));
  } catch (const fuzzy::LoadError& e) {
    // No controllers node at all (a file that is not a scenario): no line to name.
    cr.problem(ctrl.IsMap() ? at(ctrl, "rules_dir") : YAML::Node(YAML::NodeType::Undefined),
               pre("rules_dir"), e.what());
  }

  std::optional<sim::RobotModel> valid_model;
  try {
    valid_model.emplace(params, variant);
  } catch (const std::invalid_argument& e) {
    r.problem(at(root, "robot_model"), "robot_model", e.what());
    r.throw_if_any();
  }
  const sim::RobotModel& model = *valid_model;
  const control::VelocityLoopParams loop{model.reduced().mass_u,
                                         model.reduced().inertia_w,
                                         model.reduced().mcd,
                                         model.r(),
                                         model.b(),
                                         model.max_torque_nm(),
                                         cr.positive(vl, pre("velocity_loop"), "speed_gain_per_s"),
                                         cr.positive(vl, pre("velocity_loop"), "yaw_gain_per_s")};
  control::FollowerParams follower{
      model.max_torque_nm(),
      cr.positive(fo, pre("follower"), "max_reference_age_s"),
      cr.non_negative(fo, pre("follower"), "brake_speed_gain"),
      cr.non_negative(fo, pre("follower"), "brake_yaw_gain"),
      {cr.positive(fo, pre("follower"), "derivative_time_constant_s"),
       cr.positive(fo, pre("follower"), "heading_blend_speed_mps"),
       cr.flag(fo, pre("follower"), "approach_backward"),
       cr.positive(fo, pre("follower"), "backward_catch_up_s"),
       cr.non_negative(fo, pre("follower"), "backward_hysteresis_mps")}};
  control::KinematicParams kinematic{
      {cr.positive(ki, pre("kinematic"), "derivative_time_constant_s"),
       cr.positive(ki, pre("kinematic"), "heading_blend_speed_mps"),
       cr.flag(ki, pre("kinematic"), "approach_backward"),
       cr.positive(ki, pre("kinematic"), "backward_catch_up_s"),
       cr.non_negative(ki, pre("kinematic"), "backward_hysteresis_mps")},
      cr.flag(ki, pre("kinematic"), "feedforward"),
      cr.positive(ki, pre("kinematic"), "max_wheel_speed_radps"),
      model.r(),
      model.b()};
  control::DesaiParams desai{cr.positive(de, pre("desai"), "lookahead_m"),
                             cr.positive(de, pre("desai"), "heading_blend_speed_mps"),
                             cr.positive(de, pre("desai"), "distance_gain_per_s"),
                             cr.positive(de, pre("desai"), "bearing_gain_per_s"),
                             cr.positive(de, pre("desai"), "max_wheel_speed_radps"),
                             model.r(),
                             model.b()};
  control::TrackerParams tracker{
      cr.positive(tr, pre("tracker"), "k_x_per_s"), cr.positive(tr, pre("tracker"), "k_y_per_m2"),
      cr.positive(tr, pre("tracker"), "k_theta_per_m"),
      cr.non_negative(tr, pre("tracker"), "min_heading_speed_mps"), loop};
  if (ctrl_file != path) {
    try {
      cr.throw_if_any();
    } catch (const InputError& e) {
      r.problem(at(root, "controllers"), "controllers", e.what());
    }
  }

  // Formation shapes and schedule.
  const YAML::Node form = r.child(root, "", "formation", true);
  r.only(form, "formation", {"shapes_dir", "initial", "schedule", "transition"});
  const std::string transition_kind =
      r.text(form, "formation", "transition", std::string("direct"));
  if (transition_kind != "direct" && transition_kind != "planned")
    r.problem(at(form, "transition"), "formation.transition",
              "'" + transition_kind + "' is not 'direct' (the paper's) or 'planned'");
  const std::string shapes_text = r.text(form, "formation", "shapes_dir");
  const std::string shapes_dir = fs::absolute(relative_to(path, shapes_text)).lexically_normal();
  if (!shapes_text.empty()) {  // missing: reported above; never the scenario's own folder
    try {
      sc.shapes = load_shapes(shapes_dir);
    } catch (const InputError& e) {
      r.problem(at(form, "shapes_dir"), "formation.shapes_dir", e.what());
    }
  }

  // Leader and path.
  const YAML::Node leader = r.child(root, "", "leader", true);
  r.only(leader, "leader", {"id", "path", "start"});
  sc.run.leader_id = static_cast<std::uint32_t>(r.whole(leader, "leader", "id", kMaxRobotId));
  const YAML::Node pathn = r.child(leader, "leader", "path", true);
  r.only(pathn, "leader.path", {"geometry", "speed"});
  const control::GeometrySpec geometry =
      read_geometry(r, r.child(pathn, "leader.path", "geometry", true), "leader.path.geometry");
  const control::SpeedProfile speed =
      read_speed(r, r.child(pathn, "leader.path", "speed", true), "leader.path.speed");
  if (r.ok()) {
    try {
      sc.run.path = std::make_shared<control::ReferencePath>(geometry, speed);
    } catch (const std::invalid_argument& e) {
      r.problem(pathn, "leader.path", e.what());
    }
  }

  // Followers.
  const YAML::Node followers = r.child(root, "", "followers", true);
  std::set<std::uint32_t> ids = {sc.run.leader_id};
  struct FollowerEntry {
    std::uint32_t id;
    formation::ControllerKind kind;
    std::optional<sim::RobotState> start;
  };
  std::vector<FollowerEntry> entries;
  auto read_start = [&](const YAML::Node& n, const std::string& prefix) {
    r.only(n, prefix, {"x_m", "y_m", "heading_deg"});
    sim::RobotState s;
    s.x0_m = r.any(n, prefix, "x_m");
    s.y0_m = r.any(n, prefix, "y_m");
    s.phi_rad = r.any(n, prefix, "heading_deg") * kDeg;
    return s;
  };
  if (followers.IsDefined() && !followers.IsSequence())
    r.problem(followers, "followers", "must be a list");
  if (followers.IsDefined() && followers.IsSequence()) {
    for (std::size_t i = 0; i < followers.size(); ++i) {
      const std::string prefix = "followers[" + std::to_string(i) + "]";
      const YAML::Node f = followers[i];
      r.only(f, prefix, {"id", "controller", "start"});
      FollowerEntry e{static_cast<std::uint32_t>(r.whole(f, prefix, "id", kMaxRobotId)),
                      formation::ControllerKind::kFuzzy, std::nullopt};
      if (!ids.insert(e.id).second)
        r.problem(at(f, "id"), prefix + ".id",
                  "robot " + std::to_string(e.id) + " is defined twice");
      try {
        e.kind = formation::parse_controller_kind(r.text(f, prefix, "controller"));
      } catch (const std::invalid_argument& ex) {
        r.problem(at(f, "controller"), prefix + ".controller", ex.what());
      }
      if (at(f, "start").IsDefined()) e.start = read_start(at(f, "start"), prefix + ".start");
      entries.push_back(e);
      sc.follower_ids.push_back(e.id);
    }
  }

  // Where the shapes would put this fleet: two slots (or a slot and the leader) closer than the
  // robots are long would stand robots in each other. Chained slots are placed as on a straight
  // run, every robot heading as the leader.
  for (const auto& [name, shape] : sc.shapes)
    if (const auto near = closest_slots(shape.slots_for(sc.follower_ids.size()));
        near && near->distance_m < sc.metrics.footprint.length_m)
      r.problem(at(form, "shapes_dir"), "formation.shapes_dir",
                "formation '" + name + "': " + near->what + " are " + shortest(near->distance_m) +
                    " m apart, less than the robots' " + shortest(sc.metrics.footprint.length_m) +
                    " m length");

  // Plans: the initial formation at t = 0 and the schedule.
  const std::string initial = r.text(form, "formation", "initial");
  auto plan_for = [&](const std::string& shape, double at, const YAML::Node& where,
                      const std::string& key) -> std::optional<formation::Plan> {
    const auto it = sc.shapes.find(shape);
    if (it == sc.shapes.end()) {
      if (!sc.shapes.empty()) r.problem(where, key, "unknown formation '" + shape + "'");
      return std::nullopt;
    }
    auto resolved = formation::resolve(it->second, sc.run.leader_id, sc.follower_ids,
                                       static_cast<std::uint32_t>(sc.run.plans.size() + 1), at);
    if (!resolved.plan) r.problem(where, key, resolved.error);
    return resolved.plan;
  };
  if (auto p = plan_for(initial, 0.0, at(form, "initial"), "formation.initial"))
    sc.run.plans.push_back(*p);
  const YAML::Node schedule = r.child(form, "formation", "schedule", false);
  if (schedule.IsDefined() && schedule.IsSequence()) {
    for (std::size_t i = 0; i < schedule.size(); ++i) {
      const std::string prefix = "formation.schedule[" + std::to_string(i) + "]";
      r.only(schedule[i], prefix, {"at_s", "shape"});
      const double at_s = r.positive(schedule[i], prefix, "at_s");
      if (auto p = plan_for(r.text(schedule[i], prefix, "shape"), at_s, at(schedule[i], "shape"),
                            prefix + ".shape"))
        sc.run.plans.push_back(*p);
    }
  }

  // The network between the robots (docs/scenarios.md, "network").
  if (at(root, "link").IsDefined())
    r.problem(at(root, "link"), "link",
              "moved: noise is per link (network.links[].noise), the filter is network.filter");
  std::optional<formation::ReferenceFilterParams> filter;
  std::optional<formation::CompensationParams> compensation;
  sc.run.network.seed = sc.seed;
  const YAML::Node net = r.child(root, "", "network", false);
  r.only(net, "network", {"model", "links", "filter", "compensation", "radio"});
  if (net.IsDefined()) {
    sc.network_model = r.text(net, "network", "model", "sim");
    if (sc.network_model != "sim" && sc.network_model != "transport" && sc.network_model != "ns3")
      r.problem(at(net, "model"), "network.model", "must be sim, transport or ns3");
    if (sc.network_model == "ns3")
      read_radio(r, net, sc);
    else if (at(net, "radio").IsDefined())
      r.problem(at(net, "radio"), "network.radio", "is the ns3 model's (network.model: ns3)");
    if (sc.network_model == "ns3" && at(net, "links").IsDefined())
      r.problem(
          at(net, "links"), "network.links",
          "the ns3 model's channel decides every delivery (network.radio), not per-link rules");
    if (sc.network_model == "transport" && sc.mode == TimingMode::kLockstep)
      r.problem(at(net, "model"), "network.model",
                "transport impairs the datagrams in wall-clock time, which a lockstep run does not "
                "follow: use it with timing.mode: realtime (or model: sim)");
    const YAML::Node links = r.child(net, "network", "links", false);
    if (links.IsDefined() && !links.IsSequence())
      r.problem(links, "network.links", "must be a list of links");
    for (std::size_t i = 0; links.IsDefined() && links.IsSequence() && i < links.size(); ++i) {
      const std::string pre = "network.links[" + std::to_string(i) + "]";
      const YAML::Node l = links[i];
      r.only(l, pre,
             {"from", "to", "topic", "delay_ms", "jitter_ms", "loss", "burst", "duplicate",
              "bandwidth_kbps", "noise"});
      formation::LinkRule rule;
      for (auto [key, end] : {std::pair{"from", &rule.from}, std::pair{"to", &rule.to}}) {
        const std::string who = r.text(l, pre, key, "*");
        if (who == "*") continue;
        if (who == "manager") {
          r.problem(l[key], pre + "." + key,
                    "the manager's links carry plans, which the sim model does not impair "
                    "(only robot-to-robot poses)");
          continue;
        }
        char* rest = nullptr;
        const unsigned long id = std::strtoul(who.c_str(), &rest, 10);
        if (who.empty() || *rest || !ids.count(static_cast<std::uint32_t>(id)))
          r.problem(l[key], pre + "." + key,
                    "'" + who + "' is not a robot of this scenario (nor '*')");
        else
          *end = static_cast<std::uint32_t>(id);
      }
      const std::string topic = r.text(l, pre, "topic", "pose");
      if (topic == "plan" || topic == "torque")
        r.problem(at(l, "topic"), pre + ".topic",
                  "the sim model impairs robot-to-robot poses only ('" + topic +
                      "' travels reliably between the services)");
      else if (topic != "pose" && topic != "*")
        r.problem(at(l, "topic"), pre + ".topic", "must be pose, plan, torque or *");
      formation::LinkImpairment& im = rule.impairment;
      im.delay_ms = r.non_negative(l, pre, "delay_ms", 0.0);
      im.jitter_ms = r.non_negative(l, pre, "jitter_ms", 0.0);
      const auto probability = [&](const YAML::Node& node, const std::string& prefix,
                                   const std::string& key, double fallback) {
        const double p = r.non_negative(node, prefix, key, fallback);
        if (p > 1.0) r.problem(node[key], prefix + "." + key, "is a probability: at most 1");
        return p;
      };
      im.loss = probability(l, pre, "loss", 0.0);
      im.duplicate = probability(l, pre, "duplicate", 0.0);
      im.bandwidth_kbps = r.non_negative(l, pre, "bandwidth_kbps", 0.0);
      if (im.bandwidth_kbps > 0.0 && sc.network_model != "transport")
        r.problem(at(l, "bandwidth_kbps"), pre + ".bandwidth_kbps",
                  "a capacity limits datagrams on the wire: model: transport only (a pose "
                  "sample every tick is a few kbit/s)");
      if (at(l, "burst").IsDefined()) {
        const YAML::Node bn = at(l, "burst");
        const std::string bp = pre + ".burst";
        r.only(bn, bp, {"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad"});
        formation::BurstLoss burst;
        burst.p_good_to_bad = probability(bn, bp, "p_good_to_bad", burst.p_good_to_bad);
        burst.p_bad_to_good = probability(bn, bp, "p_bad_to_good", burst.p_bad_to_good);
        burst.loss_good = probability(bn, bp, "loss_good", burst.loss_good);
        burst.loss_bad = probability(bn, bp, "loss_bad", burst.loss_bad);
        if (at(l, "loss").IsDefined())
          r.problem(at(l, "loss"), pre + ".loss", "give loss or burst, not both");
        im.burst = burst;
      }
      if (at(l, "noise").IsDefined()) {
        const YAML::Node nn = at(l, "noise");
        const std::string np = pre + ".noise";
        r.only(nn, np, {"position_m", "heading_rad", "speed_mps", "yaw_rate_radps"});
        im.noise.position_m = r.non_negative(nn, np, "position_m", 0.0);
        im.noise.heading_rad = r.non_negative(nn, np, "heading_rad", 0.0);
        im.noise.speed_mps = r.non_negative(nn, np, "speed_mps", 0.0);
        im.noise.yaw_rate_radps = r.non_negative(nn, np, "yaw_rate_radps", 0.0);
      }
      sc.run.network.links.push_back(rule);
    }
    if (at(net, "filter").IsDefined()) {
      const YAML::Node fn = at(net, "filter");
      r.only(fn, "network.filter", {"position_gain", "heading_gain", "rate_gain"});
      filter.emplace();
      for (auto [key, value] : {std::pair{"position_gain", &filter->position_gain},
                                std::pair{"heading_gain", &filter->heading_gain},
                                std::pair{"rate_gain", &filter->rate_gain}}) {
        *value = r.positive(fn, "network.filter", key, *value);
        if (*value > 1.0)
          r.problem(fn[key], std::string("network.filter.") + key, "must be at most 1");
      }
    }
    if (at(net, "compensation").IsDefined()) {
      const YAML::Node cn = at(net, "compensation");
      r.only(cn, "network.compensation", {"max_age_s"});
      compensation.emplace();
      compensation->max_age_s = r.positive(cn, "network.compensation", "max_age_s");
    }
  }

  // Metrics.
  const YAML::Node metrics = r.child(root, "", "metrics", false);
  r.only(metrics, "metrics",
         {"window_start_s", "settling_threshold_m", "safety_clearance_m", "clearance_from_s"});
  sc.metrics.safety_clearance_m =
      r.non_negative(metrics, "metrics", "safety_clearance_m", sc.metrics.safety_clearance_m);
  sc.metrics.window_start_s = r.non_negative(metrics, "metrics", "window_start_s", 20.0);
  sc.metrics.settling_threshold_m = r.positive(metrics, "metrics", "settling_threshold_m", 0.1);
  sc.metrics.clearance_from_s =
      r.non_negative(metrics, "metrics", "clearance_from_s", sc.metrics.window_start_s);
  sc.metrics.control_period_s = sc.run.control_period_s;
  if (sc.run.network.radio) sc.metrics.pose_every_ticks = sc.run.network.radio->pose_every_ticks;

  // The world sample carries the channel's arrivals of a tick: 4096 of them, every robot
  // hearing every other among 64 (idl/echelon.idl).
  if (sc.run.network.radio && entries.size() + 1 > 64)
    r.problem_at("network.model", "ns3 carries the poses of at most 64 robots (this scenario has " +
                                      std::to_string(entries.size() + 1) + ")");
  r.throw_if_any();  // what follows needs a consistent scenario

  // Robots: the leader at its start (the path's start by default), followers at theirs or
  // drawn at random around their desired poses in the initial formation.
  sim::RobotState leader_start;
  {
    const control::PathSample s0 = sc.run.path->sample(0.0);
    leader_start.x0_m = s0.x_m, leader_start.y0_m = s0.y_m, leader_start.phi_rad = s0.heading_rad;
    if (at(leader, "start").IsDefined())
      leader_start = read_start(at(leader, "start"), "leader.start");
  }
  std::map<std::uint32_t, sim::RobotState> starts = {{sc.run.leader_id, leader_start}};
  const YAML::Node poses = r.child(root, "", "initial_poses", false);
  r.only(poses, "initial_poses", {"random"});
  const YAML::Node random = poses.IsDefined() ? at(poses, "random") : YAML::Node();
  std::mt19937_64 rng(sc.seed);
  const formation::Plan& first = sc.run.plans.front();
  for (const FollowerEntry& e : entries) {
    if (e.start) {
      starts[e.id] = *e.start;
      continue;
    }
    if (!random.IsDefined()) {
      r.problem_at("followers", "robot " + std::to_string(e.id) +
                                    " has no start and initial_poses.random is not given");
      continue;
    }
    const double radius = r.positive(random, "initial_poses.random", "radius_m");
    const double separation = r.non_negative(random, "initial_poses.random", "min_separation_m");
    // Desired pose at t = 0 from its reference's start (references come first in a plan).
    // (A robot with no slot, or whose reference could not be placed, has its problem listed.)
    const formation::Assignment* a = first.find(e.id);
    if (!a || !starts.count(a->reference_id)) continue;
    const sim::RobotState& ref = starts.at(a->reference_id);
    const auto vf =
        control::virtual_follower({ref.x0_m, ref.y0_m, ref.phi_rad, 0, 0}, a->offset, 0.05);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double rr = radius * std::sqrt(u(rng)), ang = 2.0 * M_PI * u(rng);
      sim::RobotState s;
      s.x0_m = vf.x_m + rr * std::cos(ang);
      s.y0_m = vf.y_m + rr * std::sin(ang);
      s.phi_rad = M_PI * (2.0 * u(rng) - 1.0);
      placed = true;
      for (const auto& [id, other] : starts)
        if (std::hypot(other.x0_m - s.x0_m, other.y0_m - s.y0_m) < separation) placed = false;
      if (placed) starts[e.id] = s;
    }
    if (!placed)
      r.problem(random, "initial_poses.random",
                "cannot place robot " + std::to_string(e.id) + " " + std::to_string(separation) +
                    " m from the others within " + std::to_string(radius) + " m of its slot");
  }

  // Disturbances.
  std::map<std::uint32_t, std::vector<sim::Disturbance>> disturbances;
  const YAML::Node dist = r.child(root, "", "disturbances", false);
  if (dist.IsDefined() && dist.IsSequence()) {
    for (std::size_t i = 0; i < dist.size(); ++i) {
      const std::string prefix = "disturbances[" + std::to_string(i) + "]";
      const YAML::Node d = dist[i];
      r.only(d, prefix, {"robot", "start_s", "end_s", "force_n", "torque_nm"});
      const auto robot = static_cast<std::uint32_t>(r.whole(d, prefix, "robot", kMaxRobotId));
      if (!ids.count(robot)) r.problem(at(d, "robot"), prefix + ".robot", "no such robot");
      sim::Disturbance x;
      x.start_s = r.non_negative(d, prefix, "start_s");
      x.end_s = r.positive(d, prefix, "end_s");
      if (x.end_s <= x.start_s)
        r.problem(at(d, "end_s"), prefix + ".end_s", "must be after start_s");
      const YAML::Node f = at(d, "force_n");
      if (f.IsDefined()) {
        if (!f.IsSequence() || f.size() != 2)
          r.problem(f, prefix + ".force_n", "must be [fx, fy]");
        else
          x.wrench.fx_n = r.element(f[0], prefix + ".force_n").value_or(0.0),
          x.wrench.fy_n = r.element(f[1], prefix + ".force_n").value_or(0.0);
      }
      x.wrench.mz_nm = r.any(d, prefix, "torque_nm", 0.0);
      disturbances[robot].push_back(x);
    }
  }

  // Faults (docs/scenarios.md, "faults"): robot loss and failover, and agents made silent in
  // process for the experiments.
  const YAML::Node faults = r.child(root, "", "faults", false);
  r.only(faults, "faults", {"supervise", "loss_after_s", "silent"});
  sc.run.supervisor.enabled = r.flag(faults, "faults", "supervise", true);
  sc.run.supervisor.loss_after_s = r.positive(faults, "faults", "loss_after_s", 0.5);
  const YAML::Node silent = r.child(faults, "faults", "silent", false);
  const bool listed = silent.IsDefined() && silent.IsSequence();  // (a missing key: no Type())
  if (silent.IsDefined() && !listed)
    r.problem(silent, "faults.silent", "must be a list of {robot, from_s, to_s}");
  for (std::size_t i = 0; listed && i < silent.size(); ++i) {
    const std::string prefix = "faults.silent[" + std::to_string(i) + "]";
    const YAML::Node s = silent[i];
    r.only(s, prefix, {"robot", "from_s", "to_s"});
    experiment::SilentAgent a;
    a.robot = static_cast<std::uint32_t>(r.whole(s, prefix, "robot", kMaxRobotId));
    if (!ids.count(a.robot)) r.problem(at(s, "robot"), prefix + ".robot", "no such robot");
    a.from_s = r.non_negative(s, prefix, "from_s");
    a.to_s = r.positive(s, prefix, "to_s", std::numeric_limits<double>::infinity());
    if (a.to_s <= a.from_s) r.problem(at(s, "to_s"), prefix + ".to_s", "must be after from_s");
    sc.run.silent.push_back(a);
  }
  // The safety filter (docs/controller-design.md, "The safety filter"): under every robot's
  // controller. Its defaults come from what the scenario says elsewhere: the clearance the
  // metrics check, the drivers' watchdog (how a silent robot brakes) and the loss limit (when a
  // peer not heard of is taken as silent).
  const YAML::Node safety_node = r.child(root, "", "safety", false);
  r.only(
      safety_node, "safety",
      {"enabled", "clearance_m", "brake_decel_mps2", "brake_yaw_decel_radps2", "peer_decel_mps2",
       "peer_silent_after_s", "model_margin_m", "yield_after_s", "yield_for_s", "yield_speed_mps"});
  formation::SafetyParams safety;
  safety.enabled = r.flag(safety_node, "safety", "enabled", false);
  safety.clearance_m =
      r.non_negative(safety_node, "safety", "clearance_m", sc.metrics.safety_clearance_m);
  safety.brake_decel_mps2 =
      r.positive(safety_node, "safety", "brake_decel_mps2", safety.brake_decel_mps2);
  safety.brake_yaw_decel_radps2 =
      r.positive(safety_node, "safety", "brake_yaw_decel_radps2", safety.brake_yaw_decel_radps2);
  safety.peer_decel_mps2 =
      r.positive(safety_node, "safety", "peer_decel_mps2", watchdog.deceleration_mps2);
  safety.peer_silent_after_s =
      r.positive(safety_node, "safety", "peer_silent_after_s", sc.run.supervisor.loss_after_s);
  safety.watchdog_timeout_s = watchdog.timeout_s;
  safety.model_margin_m =
      r.non_negative(safety_node, "safety", "model_margin_m", safety.model_margin_m);
  safety.yield_after_s =
      r.non_negative(safety_node, "safety", "yield_after_s", safety.yield_after_s);
  safety.yield_for_s = r.non_negative(safety_node, "safety", "yield_for_s", safety.yield_for_s);
  safety.yield_speed_mps =
      r.non_negative(safety_node, "safety", "yield_speed_mps", safety.yield_speed_mps);
  // The brakes must be within what the motors can do at cruise: both wheels' torque for
  // both decelerations at 1 m/s and 1 rad/s.
  if (safety.enabled) {
    const double need =
        loop.wheel_radius_m * (loop.mass_u_kg * safety.brake_decel_mps2 + loop.mcd_kgm) +
        loop.wheel_radius_m * (loop.inertia_w_kgm2 * safety.brake_yaw_decel_radps2 + loop.mcd_kgm) /
            loop.half_track_m;
    if (need > 2.0 * loop.max_torque_nm)
      r.problem(at(safety_node, "brake_decel_mps2"), "safety.brake_decel_mps2",
                "with brake_yaw_decel_radps2 needs more torque than the motors have (" +
                    std::to_string(need) + " of " + std::to_string(2.0 * loop.max_torque_nm) +
                    " N m at 1 m/s and 1 rad/s)");
  }
  sc.run.shapes = sc.shapes;
  r.throw_if_any();

  // The run: the leader first, then the followers in file order.
  std::vector<std::uint32_t> order = {sc.run.leader_id};
  order.insert(order.end(), sc.follower_ids.begin(), sc.follower_ids.end());
  for (std::uint32_t id : order) {
    sc.run.robots.push_back({id, model, starts.at(id), disturbances[id], watchdog});
    formation::AgentSpec a;
    a.id = id;
    a.path = id == sc.run.leader_id ? sc.run.path : nullptr;
    a.tracker = tracker;
    a.follower = follower;
    a.kinematic = kinematic;
    a.desai = desai;
    a.loop = loop;
    a.chain = chain;
    a.follower_rules = follower_rules;
    a.kinematic_rules = kinematic_rules;
    a.reference_filter = filter;
    a.compensation = compensation;
    if (safety.enabled) a.safety = safety;
    a.footprint = sc.metrics.footprint;
    a.fleet = order;
    // Every agent has the leader's path: a follower may be promoted to lead (supervisor.hpp),
    // and planned transitions predict the leader along it.
    a.leader_path = sc.run.path;
    if (transition_kind == "planned") a.transition = transition;
    for (const FollowerEntry& e : entries)
      if (e.id == id) a.controller = e.kind;
    sc.run.agents.push_back(std::move(a));
  }

  // The resolved scenario: files inlined, folders absolute, starts explicit.
  YAML::Node resolved = YAML::Clone(root);
  resolved["seed"] = sc.seed;
  resolved["robot_model"] = robot_node;
  YAML::Node ctrl_inline = YAML::Clone(ctrl);
  ctrl_inline["rules_dir"] = rules_dir;
  resolved["controllers"] = ctrl_inline;
  resolved["formation"]["shapes_dir"] = shapes_dir;
  resolved.remove("initial_poses");
  YAML::Node lead = resolved["leader"];
  auto start_node = [](const sim::RobotState& s) {
    YAML::Node n;
    n["x_m"] = s.x0_m;
    n["y_m"] = s.y0_m;
    n["heading_deg"] = s.phi_rad / kDeg;
    return n;
  };
  lead["start"] = start_node(leader_start);
  for (std::size_t i = 0; i < entries.size(); ++i)
    resolved["followers"][i]["start"] = start_node(starts.at(entries[i].id));
  YAML::Emitter out;
  emit_double_precision(out);
  out << resolved;
  sc.resolved_yaml = std::string("# resolved from ") + path + "\n" + out.c_str() + "\n";
  return sc;
}
}  // namespace

}  // namespace echelon
