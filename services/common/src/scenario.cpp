#include "echelon/common/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "echelon/channels/ns3_channel.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "yaml_fields.hpp"
#include "yaml_reader.hpp"

namespace echelon {

namespace fs = std::filesystem;

namespace {
constexpr double kMaxRobotId = 2147483647.0;  // robot ids are 32-bit keys on the wire

using yaml::Absent;
using yaml::at;
using yaml::load_yaml;
using yaml::Reader;

constexpr double kDeg = M_PI / 180.0;

fs::path relative_to(const std::string& file, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p : fs::path(file).parent_path() / p;
}

// A robot model (a file of its own, or inline in a resolved scenario): every parameter of the
// dynamics must be given; the outline, the variant and the drivers' watchdog have defaults.
struct RobotModelSpec {
  sim::RobotParams params = sim::RobotParams::table1();
  sim::ModelVariant variant = sim::ModelVariant::kFirstPrinciples;
  formation::Footprint footprint;
  sim::WatchdogParams watchdog;  // the motor drivers' command watchdog (docs/dynamics.md)

  template <class Fields>
  void fields(Fields& f) {
    params.fields(f);
    f.optional_from_here();
    f.one_of("model", variant,
             {std::pair{"first-principles", sim::ModelVariant::kFirstPrinciples},
              std::pair{"paper", sim::ModelVariant::kPaperEq5}});
    footprint.fields(f);
    f.section("watchdog", watchdog);
  }
};

RobotModelSpec read_robot(Reader& r, const YAML::Node& n, const std::string& prefix) {
  RobotModelSpec spec;
  yaml::read_fields(r, n, prefix, Absent::kMissing, spec);
  return spec;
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
  const RobotModelSpec spec = read_robot(r, n, "");
  r.throw_if_any();
  return sim::RobotModel(spec.params, spec.variant);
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
// (4 + 248; tests/common checks it against the generated type).
constexpr std::uint32_t kPoseOnAirBytes = 20 + 12 + 24 + 24 + 4 + 248;

// `timing:`.
struct Timing {
  // Resolved once the mode is known: 1 in real time, 0 (no ceiling) in lockstep.
  static constexpr double kByMode = std::numeric_limits<double>::quiet_NaN();

  TimingMode mode = TimingMode::kLockstep;
  double control_period_s = 0.02;
  int physics_substeps = 20;
  sim::TorqueProfile torque_profile = sim::TorqueProfile::kHeld;
  // Real time: sim seconds per wall second. Lockstep: a ceiling on the speed (0: as fast as
  // the machine allows).
  double realtime_factor = kByMode;
  double torque_lifespan_s = 0.1;  // real time: older torques are not applied

  template <class Fields>
  void fields(Fields& f) {
    f.one_of("mode", mode,
             {std::pair{"lockstep", TimingMode::kLockstep},
              std::pair{"realtime", TimingMode::kRealtime}});
    f.positive("control_period_s", control_period_s);
    // At most 10000 integration steps a control period (a 0.02 s period: 2 us steps).
    f.whole("physics_substeps", physics_substeps, 1, 10000);
    f.optional_from_here();
    f.one_of("torque_profile", torque_profile,
             {std::pair{"held", sim::TorqueProfile::kHeld},
              std::pair{"linear", sim::TorqueProfile::kLinear}});
    f.non_negative("realtime_factor", realtime_factor);
    f.positive("torque_lifespan_s", torque_lifespan_s);
  }
};

// `controllers:` (config/controllers.yaml). The gains must all be given; the planned
// transitions' parameters have defaults. What the robot model decides (torque limit, wheel
// geometry, inertia) is filled in from it.
struct Controllers {
  std::string rules_dir;
  control::FollowerParams follower{};
  control::KinematicParams kinematic{};
  control::DesaiParams desai{};
  control::TrackerParams tracker{};  // with its velocity loop, which the baselines share
  formation::ChainParams chain;
  formation::TransitionParams transition;
  std::shared_ptr<const control::FollowerRules> follower_rules;  // from rules_dir
  std::shared_ptr<const control::KinematicRules> kinematic_rules;
  YAML::Node source;  // what was read: the file's tree, or the scenario's inline map

  template <class Fields>
  void fields(Fields& f) {
    f.text("rules_dir", rules_dir);
    f.section("follower", follower, Absent::kMissing);
    f.section("kinematic", kinematic, Absent::kMissing);
    f.section("desai", desai, Absent::kMissing);
    f.section("tracker", tracker, Absent::kMissing);
    f.section("velocity_loop", tracker.loop, Absent::kMissing);
    f.section("chain", chain, Absent::kMissing);
    f.section("transition", transition);
  }
};

// `initial_poses.random:`.
struct RandomStarts {
  double radius_m = 0.0;
  double min_separation_m = 0.0;
  template <class Fields>
  void fields(Fields& f) {
    f.positive("radius_m", radius_m);
    f.non_negative("min_separation_m", min_separation_m);
  }
};

// Keys whose default is another key's value: what `echelon keys` says. A resolved scenario
// leaves them out when the scenario does, so that they still follow that key when a tool edits
// the resolved file (a shorter control period, a later metrics window).
const std::map<std::string, std::string> kDerivedDefaults = {
    {"controllers.transition.min_clearance_m", "0.1, or clearance_m if smaller"},
    {"metrics.clearance_from_s", "metrics.window_start_s"},
    {"safety.clearance_m", "metrics.safety_clearance_m"},
    {"safety.peer_decel_mps2", "robot_model.watchdog.deceleration_mps2"},
    {"safety.peer_silent_after_s", "faults.loss_after_s"},
    {"network.radio.send_spread_ms", "the control period"},
};
// And the default that depends on the mode, which a resolved scenario states.
constexpr const char* kRealtimeFactorDefault = "1 in real time, 0 (no ceiling) in lockstep";

// Removes the derived keys the scenario did not give (`given`: the scenario with its
// controllers file inlined) from its resolved copy.
void keep_derived(const YAML::Node& given, YAML::Node& resolved) {
  for (const auto& [key, from] : kDerivedDefaults) {
    std::vector<std::string> path;
    std::stringstream parts(key);
    for (std::string part; std::getline(parts, part, '.');) path.push_back(part);
    YAML::Node in = given, out = resolved;  // rebound with reset(), never assigned
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      in.reset(at(in, path[i].c_str()));
      out.reset(at(out, path[i].c_str()));
    }
    if (!at(in, path.back().c_str()).IsDefined() && out.IsMap()) out.remove(path.back());
  }
}

// network.radio (network.model: ns3): the radio every robot has and the channel between them.
void read_radio(Reader& r, const YAML::Node& net, Scenario& sc) {
  formation::RadioSpec radio;
  const YAML::Node rn = r.child(net, "network", "radio", false);
  const std::string pre = "network.radio";
  yaml::read_fields(r, rn, pre, Absent::kKeepsDefault, radio, {"pose_rate_hz"});
  // Resolved as the channel takes it: the whole control period.
  if (radio.send_spread_ms < 0.0) radio.send_spread_ms = sc.run.control_period_s * 1e3;
  if (rn.IsDefined()) {
    bool ofdm = false;
    for (double rate : {6.0, 9.0, 12.0, 18.0, 24.0, 36.0, 48.0, 54.0})
      ofdm = ofdm || rate == radio.rate_mbps;
    if (!ofdm)
      r.problem(at(rn, "rate_mbps"), pre + ".rate_mbps",
                "must be an OFDM rate: 6, 9, 12, 18, 24, 36, 48 or 54");
    if (radio.nakagami_m > 0.0 && radio.nakagami_m < 0.5)
      r.problem(at(rn, "nakagami_m"), pre + ".nakagami_m", "must be 0 (no fading) or at least 0.5");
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

void read_timing(Reader& r, const YAML::Node& root, Scenario& sc, Timing& timing) {
  const YAML::Node n = r.child(root, "", "timing", true);
  yaml::read_fields(r, n, "timing", Absent::kMissing, timing);
  sc.mode = timing.mode;
  sc.run.control_period_s = timing.control_period_s;
  sc.run.physics_substeps = timing.physics_substeps;
  sc.run.torque_profile = timing.torque_profile;
  if (std::isnan(timing.realtime_factor))
    timing.realtime_factor = sc.mode == TimingMode::kRealtime ? 1.0 : 0.0;
  if (sc.mode == TimingMode::kRealtime && timing.realtime_factor == 0.0)
    r.problem(at(n, "realtime_factor"), "timing.realtime_factor", "must be > 0 in real time");
  sc.realtime_factor = timing.realtime_factor;
  sc.torque_lifespan_s = timing.torque_lifespan_s;
}

// The robot model: a file, or inline (a resolved scenario).
RobotModelSpec read_robot_model(Reader& r, const std::string& path, const YAML::Node& root) {
  RobotModelSpec spec;
  const YAML::Node n = r.child(root, "", "robot_model", true);
  if (n.IsDefined() && n.IsScalar()) {
    const std::string file = relative_to(path, n.as<std::string>()).string();
    try {
      Reader rr(file);
      spec = read_robot(rr, load_yaml(file), "");
      rr.throw_if_any();
    } catch (const InputError& e) {
      r.problem(at(root, "robot_model"), "robot_model", e.what());
    }
  } else if (n.IsDefined() && n.IsMap()) {
    spec = read_robot(r, n, "robot_model");
  }
  return spec;
}

// The controllers: a file, or inline. A file's problems are listed under `controllers`.
Controllers read_controllers(Reader& r, const std::string& path, const YAML::Node& root) {
  YAML::Node ctrl = r.child(root, "", "controllers", true);
  std::string file = path;
  if (ctrl.IsDefined() && ctrl.IsScalar()) {
    file = relative_to(path, ctrl.as<std::string>()).string();
    try {
      ctrl.reset(load_yaml(file));  // (assigning would write the file into the scenario's tree)
    } catch (const InputError& e) {
      r.problem(at(root, "controllers"), "controllers", e.what());
      ctrl.reset();
    }
  }
  // A file's problems are listed under `controllers`; inline ones (a resolved scenario) as
  // the scenario's own.
  Reader file_reader(file);
  Reader& cr = file == path ? r : file_reader;
  const std::string cp = file == path ? "controllers" : "";
  Controllers c;
  c.source = ctrl;
  yaml::read_fields(cr, ctrl, cp, Absent::kMissing, c);
  c.rules_dir = fs::absolute(relative_to(file, c.rules_dir)).lexically_normal();
  try {
    c.follower_rules =
        std::make_shared<control::FollowerRules>(control::FollowerRules::load(c.rules_dir));
    c.kinematic_rules =
        std::make_shared<control::KinematicRules>(control::KinematicRules::load(c.rules_dir));
  } catch (const fuzzy::LoadError& e) {
    // No controllers node at all (a file that is not a scenario): no line to name.
    cr.problem(at(ctrl, "rules_dir"), Reader::join(cp, "rules_dir"), e.what());
  }
  if (c.chain.ignore_error_m <= c.chain.trust_error_m)
    cr.problem(at(at(ctrl, "chain"), "ignore_error_m"), Reader::join(cp, "chain.ignore_error_m"),
               "must be larger than trust_error_m");
  const YAML::Node tn = at(ctrl, "transition");
  if (!at(tn, "min_clearance_m").IsDefined())
    c.transition.min_clearance_m = std::min(c.transition.min_clearance_m, c.transition.clearance_m);
  if (c.transition.min_clearance_m > c.transition.clearance_m)
    cr.problem(at(tn, "min_clearance_m"), Reader::join(cp, "transition.min_clearance_m"),
               "must not be larger than clearance_m");
  if (file != path) {
    try {
      cr.throw_if_any();
    } catch (const InputError& e) {
      r.problem(at(root, "controllers"), "controllers", e.what());
    }
  }
  return c;
}

// The robot model's part of the controllers' parameters.
void fit_to_model(Controllers& c, const sim::RobotModel& model,
                  const formation::Footprint& footprint) {
  control::VelocityLoopParams& loop = c.tracker.loop;
  loop.mass_u_kg = model.reduced().mass_u;
  loop.inertia_w_kgm2 = model.reduced().inertia_w;
  loop.mcd_kgm = model.reduced().mcd;
  loop.wheel_radius_m = model.r();
  loop.half_track_m = model.b();
  loop.max_torque_nm = model.max_torque_nm();
  c.follower.max_torque_nm = model.max_torque_nm();
  c.kinematic.wheel_radius_m = c.desai.wheel_radius_m = model.r();
  c.kinematic.half_track_m = c.desai.half_track_m = model.b();
  c.transition.footprint = footprint;
}

// One `network.links` entry; `ids` are the scenario's robots.
formation::LinkRule read_link(Reader& r, const YAML::Node& l, const std::string& pre,
                              const std::set<std::uint32_t>& ids, const std::string& model) {
  formation::LinkRule rule;
  formation::LinkImpairment& im = rule.impairment;
  yaml::read_fields(r, l, pre, Absent::kKeepsDefault, im,
                    {"from", "to", "topic", "burst", "noise"});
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
      r.problem(l[key], pre + "." + key, "'" + who + "' is not a robot of this scenario (nor '*')");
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
  if (im.bandwidth_kbps > 0.0 && model != "transport")
    r.problem(at(l, "bandwidth_kbps"), pre + ".bandwidth_kbps",
              "a capacity limits datagrams on the wire: model: transport only (a pose "
              "sample every tick is a few kbit/s)");
  if (at(l, "burst").IsDefined()) {
    formation::BurstLoss burst;
    yaml::read_fields(r, at(l, "burst"), pre + ".burst", Absent::kKeepsDefault, burst);
    if (at(l, "loss").IsDefined())
      r.problem(at(l, "loss"), pre + ".loss", "give loss or burst, not both");
    im.burst = burst;
  }
  if (at(l, "noise").IsDefined())
    yaml::read_fields(r, at(l, "noise"), pre + ".noise", Absent::kKeepsDefault, im.noise);
  return rule;
}

// `network:` (docs/scenarios.md): the model, the links, what the followers do with what they
// receive.
struct NetworkExtras {
  std::optional<formation::ReferenceFilterParams> filter;
  std::optional<formation::CompensationParams> compensation;
};
NetworkExtras read_network(Reader& r, const YAML::Node& root, const std::set<std::uint32_t>& ids,
                           Scenario& sc) {
  NetworkExtras extras;
  sc.run.network.seed = sc.seed;
  if (at(root, "link").IsDefined())
    r.problem(at(root, "link"), "link",
              "moved: noise is per link (network.links[].noise), the filter is network.filter");
  const YAML::Node net = r.child(root, "", "network", false);
  r.only(net, "network", {"model", "links", "filter", "compensation", "radio"});
  if (!net.IsDefined()) return extras;
  sc.network_model = r.text(net, "network", "model", "sim");
  if (sc.network_model != "sim" && sc.network_model != "transport" && sc.network_model != "ns3")
    r.problem(at(net, "model"), "network.model", "must be sim, transport or ns3");
  if (sc.network_model == "ns3")
    read_radio(r, net, sc);
  else if (at(net, "radio").IsDefined())
    r.problem(at(net, "radio"), "network.radio", "is the ns3 model's (network.model: ns3)");
  if (sc.network_model == "ns3" && at(net, "links").IsDefined())
    r.problem(at(net, "links"), "network.links",
              "the ns3 model's channel decides every delivery (network.radio), not per-link rules");
  if (sc.network_model == "transport" && sc.mode == TimingMode::kLockstep)
    r.problem(at(net, "model"), "network.model",
              "transport impairs the datagrams in wall-clock time, which a lockstep run does not "
              "follow: use it with timing.mode: realtime (or model: sim)");
  const YAML::Node links = r.child(net, "network", "links", false);
  if (links.IsDefined() && !links.IsSequence())
    r.problem(links, "network.links", "must be a list of links");
  for (std::size_t i = 0; links.IsDefined() && links.IsSequence() && i < links.size(); ++i)
    sc.run.network.links.push_back(
        read_link(r, links[i], "network.links[" + std::to_string(i) + "]", ids, sc.network_model));
  if (at(net, "filter").IsDefined())
    yaml::read_fields(r, at(net, "filter"), "network.filter", Absent::kKeepsDefault,
                      extras.filter.emplace());
  if (at(net, "compensation").IsDefined())
    yaml::read_fields(r, at(net, "compensation"), "network.compensation", Absent::kMissing,
                      extras.compensation.emplace());
  return extras;
}

// The robots at t = 0: the leader at its start (the path's start by default), followers at
// theirs or drawn at random around their desired poses in the initial formation.
sim::RobotState read_start(Reader& r, const YAML::Node& n, const std::string& prefix) {
  r.only(n, prefix, {"x_m", "y_m", "heading_deg"});
  sim::RobotState s;
  s.x0_m = r.any(n, prefix, "x_m");
  s.y0_m = r.any(n, prefix, "y_m");
  s.phi_rad = r.any(n, prefix, "heading_deg") * kDeg;
  return s;
}

struct FollowerEntry {
  std::uint32_t id;
  formation::ControllerKind kind;
  std::optional<sim::RobotState> start;
};

std::map<std::uint32_t, sim::RobotState> place_followers(Reader& r, const YAML::Node& root,
                                                         const std::vector<FollowerEntry>& entries,
                                                         const formation::Plan& first,
                                                         std::uint32_t leader_id,
                                                         const sim::RobotState& leader_start,
                                                         std::uint64_t seed) {
  std::map<std::uint32_t, sim::RobotState> starts = {{leader_id, leader_start}};
  const YAML::Node poses = r.child(root, "", "initial_poses", false);
  r.only(poses, "initial_poses", {"random"});
  const YAML::Node random = poses.IsDefined() ? at(poses, "random") : YAML::Node();
  std::optional<RandomStarts> spread;
  std::mt19937_64 rng(seed);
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
    if (!spread)
      yaml::read_fields(r, random, "initial_poses.random", Absent::kMissing, spread.emplace());
    // Around its slot as placed from its reference's start (references come first in a plan).
    // (A robot with no slot, or whose reference could not be placed, has its problem listed.)
    const formation::Assignment* a = first.find(e.id);
    if (!a || !starts.count(a->reference_id)) continue;
    const sim::RobotState& ref = starts.at(a->reference_id);
    const auto [slot_x, slot_y] =
        control::slot_position({ref.x0_m, ref.y0_m, ref.phi_rad, 0, 0}, a->offset);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double rr = spread->radius_m * std::sqrt(u(rng)), ang = 2.0 * M_PI * u(rng);
      sim::RobotState s;
      s.x0_m = slot_x + rr * std::cos(ang);
      s.y0_m = slot_y + rr * std::sin(ang);
      s.phi_rad = M_PI * (2.0 * u(rng) - 1.0);
      placed = true;
      for (const auto& [id, other] : starts)
        if (std::hypot(other.x0_m - s.x0_m, other.y0_m - s.y0_m) < spread->min_separation_m)
          placed = false;
      if (placed) starts[e.id] = s;
    }
    if (!placed)
      r.problem(random, "initial_poses.random",
                "cannot place robot " + std::to_string(e.id) + " " +
                    std::to_string(spread->min_separation_m) + " m from the others within " +
                    std::to_string(spread->radius_m) + " m of its slot");
  }
  return starts;
}

std::map<std::uint32_t, std::vector<sim::Disturbance>> read_disturbances(
    Reader& r, const YAML::Node& root, const std::set<std::uint32_t>& ids) {
  std::map<std::uint32_t, std::vector<sim::Disturbance>> disturbances;
  const YAML::Node dist = r.child(root, "", "disturbances", false);
  if (!dist.IsDefined() || !dist.IsSequence()) return disturbances;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    const std::string prefix = "disturbances[" + std::to_string(i) + "]";
    const YAML::Node d = dist[i];
    r.only(d, prefix, {"robot", "start_s", "end_s", "force_n", "torque_nm"});
    const auto robot = static_cast<std::uint32_t>(r.whole(d, prefix, "robot", kMaxRobotId));
    if (!ids.count(robot)) r.problem(at(d, "robot"), prefix + ".robot", "no such robot");
    sim::Disturbance x;
    x.start_s = r.non_negative(d, prefix, "start_s");
    x.end_s = r.positive(d, prefix, "end_s");
    if (x.end_s <= x.start_s) r.problem(at(d, "end_s"), prefix + ".end_s", "must be after start_s");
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
  return disturbances;
}

// `faults:` (docs/scenarios.md): robot loss and failover, and agents made silent in process for
// the experiments.
void read_faults(Reader& r, const YAML::Node& root, const std::set<std::uint32_t>& ids,
                 Scenario& sc) {
  const YAML::Node faults = r.child(root, "", "faults", false);
  yaml::read_fields(r, faults, "faults", Absent::kKeepsDefault, sc.run.supervisor, {"silent"});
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
}

// The safety filter (docs/controller-design.md, "The safety filter"): under every robot's
// controller. Its defaults come from what the scenario says elsewhere: the clearance the
// metrics check, the drivers' watchdog (how a silent robot brakes) and the loss limit (when a
// peer not heard of is taken as silent).
formation::SafetyParams read_safety(Reader& r, const YAML::Node& root, const Scenario& sc,
                                    const sim::WatchdogParams& watchdog,
                                    const control::VelocityLoopParams& loop) {
  formation::SafetyParams safety;
  safety.clearance_m = sc.metrics.safety_clearance_m;
  safety.peer_decel_mps2 = watchdog.deceleration_mps2;
  safety.peer_silent_after_s = sc.run.supervisor.loss_after_s;
  safety.watchdog_timeout_s = watchdog.timeout_s;
  safety.watchdog_settle_mps = watchdog.settle_speed_mps;
  const YAML::Node n = r.child(root, "", "safety", false);
  yaml::read_fields(r, n, "safety", Absent::kKeepsDefault, safety);
  // The brakes must be within what the motors can do at cruise: both wheels' torque for
  // both decelerations at 1 m/s and 1 rad/s.
  if (safety.enabled) {
    const double need =
        loop.wheel_radius_m * (loop.mass_u_kg * safety.brake_decel_mps2 + loop.mcd_kgm) +
        loop.wheel_radius_m * (loop.inertia_w_kgm2 * safety.brake_yaw_decel_radps2 + loop.mcd_kgm) /
            loop.half_track_m;
    if (need > 2.0 * loop.max_torque_nm)
      r.problem(at(n, "brake_decel_mps2"), "safety.brake_decel_mps2",
                "with brake_yaw_decel_radps2 needs more torque than the motors have (" +
                    std::to_string(need) + " of " + std::to_string(2.0 * loop.max_torque_nm) +
                    " N m at 1 m/s and 1 rad/s)");
  }
  return safety;
}

YAML::Node start_node(const sim::RobotState& s) {
  YAML::Node n;
  n["x_m"] = yaml::round_trip(s.x0_m);
  n["y_m"] = yaml::round_trip(s.y0_m);
  n["heading_deg"] = yaml::round_trip(s.phi_rad / kDeg);
  return n;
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

  Timing timing;
  read_timing(r, root, sc, timing);
  RobotModelSpec robot = read_robot_model(r, path, root);
  sc.metrics.footprint = robot.footprint;
  Controllers controllers = read_controllers(r, path, root);
  std::optional<sim::RobotModel> valid_model;
  try {
    valid_model.emplace(robot.params, robot.variant);
  } catch (const std::invalid_argument& e) {
    r.problem(at(root, "robot_model"), "robot_model", e.what());
    r.throw_if_any();
  }
  const sim::RobotModel& model = *valid_model;
  fit_to_model(controllers, model, robot.footprint);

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
  std::vector<FollowerEntry> entries;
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
      if (at(f, "start").IsDefined()) e.start = read_start(r, at(f, "start"), prefix + ".start");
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

  NetworkExtras network = read_network(r, root, ids, sc);

  // Metrics.
  const YAML::Node metrics = r.child(root, "", "metrics", false);
  yaml::read_fields(r, metrics, "metrics", Absent::kKeepsDefault, sc.metrics);
  if (!at(metrics, "clearance_from_s").IsDefined())
    sc.metrics.clearance_from_s = sc.metrics.window_start_s;
  sc.metrics.control_period_s = sc.run.control_period_s;
  if (sc.run.network.radio) sc.metrics.pose_every_ticks = sc.run.network.radio->pose_every_ticks;

  // The world sample carries the channel's arrivals of a tick: 4096 of them, every robot
  // hearing every other among 64 (idl/echelon.idl).
  if (sc.run.network.radio && entries.size() + 1 > 64)
    r.problem_at("network.model", "ns3 carries the poses of at most 64 robots (this scenario has " +
                                      std::to_string(entries.size() + 1) + ")");
  r.throw_if_any();  // what follows needs a consistent scenario

  sim::RobotState leader_start;
  {
    const control::PathSample s0 = sc.run.path->sample(0.0);
    leader_start.x0_m = s0.x_m, leader_start.y0_m = s0.y_m, leader_start.phi_rad = s0.heading_rad;
    if (at(leader, "start").IsDefined())
      leader_start = read_start(r, at(leader, "start"), "leader.start");
  }
  const std::map<std::uint32_t, sim::RobotState> starts = place_followers(
      r, root, entries, sc.run.plans.front(), sc.run.leader_id, leader_start, sc.seed);
  auto disturbances = read_disturbances(r, root, ids);
  read_faults(r, root, ids, sc);
  const formation::SafetyParams safety =
      read_safety(r, root, sc, robot.watchdog, controllers.tracker.loop);
  sc.run.shapes = sc.shapes;
  r.throw_if_any();

  // The run: the leader first, then the followers in file order.
  std::vector<std::uint32_t> order = {sc.run.leader_id};
  order.insert(order.end(), sc.follower_ids.begin(), sc.follower_ids.end());
  for (std::uint32_t id : order) {
    sc.run.robots.push_back({id, model, starts.at(id), disturbances[id], robot.watchdog});
    formation::AgentSpec a;
    a.id = id;
    a.path = id == sc.run.leader_id ? sc.run.path : nullptr;
    a.tracker = controllers.tracker;
    a.follower = controllers.follower;
    a.kinematic = controllers.kinematic;
    a.desai = controllers.desai;
    a.loop = controllers.tracker.loop;
    a.chain = controllers.chain;
    a.follower_rules = controllers.follower_rules;
    a.kinematic_rules = controllers.kinematic_rules;
    a.reference_filter = network.filter;
    a.compensation = network.compensation;
    if (safety.enabled) a.safety = safety;
    a.footprint = sc.metrics.footprint;
    a.fleet = order;
    // Every agent has the leader's path: a follower may be promoted to lead (supervisor.hpp),
    // and planned transitions predict the leader along it.
    a.leader_path = sc.run.path;
    if (transition_kind == "planned") a.transition = controllers.transition;
    for (const FollowerEntry& e : entries)
      if (e.id == id) a.controller = e.kind;
    sc.run.agents.push_back(std::move(a));
  }

  // The resolved scenario: every declared key with the value the run used (defaults written
  // out), files inlined, folders absolute, starts explicit.
  YAML::Node resolved = YAML::Clone(root);
  resolved["seed"] = sc.seed;
  yaml::write_fields(resolved["timing"], timing);
  resolved["robot_model"] = YAML::Node(YAML::NodeType::Map);
  yaml::write_fields(resolved["robot_model"], robot);
  resolved["controllers"] = YAML::Node(YAML::NodeType::Map);
  yaml::write_fields(resolved["controllers"], controllers);
  resolved["formation"]["shapes_dir"] = shapes_dir;
  resolved.remove("initial_poses");
  resolved["leader"]["start"] = start_node(leader_start);
  for (std::size_t i = 0; i < entries.size(); ++i)
    resolved["followers"][i]["start"] = start_node(starts.at(entries[i].id));
  if (YAML::Node net = resolved["network"]; net.IsMap()) {
    for (std::size_t i = 0; net["links"].IsSequence() && i < net["links"].size(); ++i) {
      formation::LinkImpairment& im = sc.run.network.links[i].impairment;
      yaml::write_fields(net["links"][i], im);
      if (im.burst) {
        net["links"][i].remove("loss");  // given with burst: the burst decides
        yaml::write_fields(net["links"][i]["burst"], *im.burst);
      }
      if (net["links"][i]["noise"]) yaml::write_fields(net["links"][i]["noise"], im.noise);
    }
    if (network.filter) yaml::write_fields(net["filter"], *network.filter);
    if (network.compensation) yaml::write_fields(net["compensation"], *network.compensation);
    if (sc.run.network.radio) yaml::write_fields(net["radio"], *sc.run.network.radio);
  }
  yaml::write_fields(resolved["metrics"], sc.metrics);
  yaml::write_fields(resolved["faults"], sc.run.supervisor);
  formation::SafetyParams safety_keys = safety;
  yaml::write_fields(resolved["safety"], safety_keys);
  YAML::Node given = YAML::Clone(root);
  given["controllers"] = YAML::Clone(controllers.source);
  keep_derived(given, resolved);
  YAML::Emitter out;
  emit_double_precision(out);
  out << resolved;
  sc.resolved_yaml = std::string("# resolved from ") + path + "\n" + out.c_str() + "\n";
  return sc;
}
}  // namespace

std::vector<ScenarioKey> scenario_keys() {
  std::vector<yaml::KeyRow> rows;
  const auto list = [&rows](const std::string& prefix, Absent absent, auto fields) {
    yaml::FieldLister lister(rows, prefix, absent);
    fields.fields(lister);
  };
  list("timing", Absent::kMissing, Timing{});
  list("robot_model", Absent::kMissing, RobotModelSpec{});
  list("controllers", Absent::kMissing, Controllers{});
  list("initial_poses.random", Absent::kMissing, RandomStarts{});
  list("network.links[]", Absent::kKeepsDefault, formation::LinkImpairment{});
  list("network.links[].burst", Absent::kKeepsDefault, formation::BurstLoss{});
  list("network.links[].noise", Absent::kKeepsDefault, formation::LinkNoise{});
  list("network.filter", Absent::kKeepsDefault, formation::ReferenceFilterParams{});
  list("network.compensation", Absent::kMissing, formation::CompensationParams{});
  list("network.radio", Absent::kKeepsDefault, formation::RadioSpec{});
  list("metrics", Absent::kKeepsDefault, experiment::MetricsOptions{});
  list("faults", Absent::kKeepsDefault, formation::SupervisorParams{});
  list("safety", Absent::kKeepsDefault, formation::SafetyParams{});
  std::vector<ScenarioKey> keys;
  for (yaml::KeyRow& row : rows) {
    const auto it = kDerivedDefaults.find(row.key);
    const bool derived = it != kDerivedDefaults.end();
    if (derived) row.fallback = it->second;
    if (row.key == "timing.realtime_factor") row.fallback = kRealtimeFactorDefault;
    keys.push_back({row.key, row.range, row.fallback, derived});
  }
  return keys;
}

}  // namespace echelon
