#include "mcap_recording.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/embedded.hpp"
#include "echelon/version.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::service {

namespace {

// A sample as it travels: Fast DDS's own CDR (encapsulation header first), what the schema's
// "cdr" message encoding means.
template <class PubSub, class T>
std::string cdr(const T& sample) {
  PubSub type;
  auto* data = const_cast<T*>(&sample);  // the type-support API takes void*
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("mcap: a sample did not serialize");
  return {reinterpret_cast<const char*>(payload.data), payload.length};
}

std::uint64_t ns(double t) {
  return t <= 0 ? 0 : static_cast<std::uint64_t>(std::llround(t * 1e9));
}

// JSON numbers: the shortest text that reads back as the same double (so the MCAP's rows equal
// the CSV's); JSON has no NaN or infinity.
std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string stamp(double t) {
  const std::uint64_t n = ns(t);
  return fmt::format(R"({{"sec":{},"nsec":{}}})", n / 1'000'000'000, n % 1'000'000'000);
}

std::string vec3(double x, double y, double z) {
  return fmt::format(R"({{"x":{},"y":{},"z":{}}})", num(x), num(y), num(z));
}

std::string pose(double x, double y, double z, double yaw) {
  return fmt::format(R"({{"position":{},"orientation":{{"x":0,"y":0,"z":{},"w":{}}}}})",
                     vec3(x, y, z), num(std::sin(yaw / 2)), num(std::cos(yaw / 2)));
}

std::string color(double r, double g, double b, double a) {
  return fmt::format(R"({{"r":{},"g":{},"b":{},"a":{}}})", r, g, b, a);
}

constexpr double kHeight = 0.4;  // m: how tall the outlines are drawn

}  // namespace

McapRecording::McapRecording(const std::string& path, const Scenario& sc, const std::string& mode)
    : writer_(path, mcap::WriterOptions{}),
      footprint_(sc.metrics.footprint),
      scene_every_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::llround(0.1 / sc.run.control_period_s)))) {
  const auto idl = [&](const char* type) {
    return writer_.add_schema(std::string("echelon::msg::") + type, "omgidl",
                              embedded::kEchelonIdl);
  };
  const auto dds_channel = [&](Channel& c, const char* type, const char* topic) {
    c.id = writer_.add_channel(idl(type), topic, "cdr",
                               {{"dds_type", std::string("echelon::msg::") + type}});
  };
  dds_channel(world_, "WorldState", "echelon/world_state");
  dds_channel(torque_, "WheelTorque", "echelon/wheel_torque");
  dds_channel(pose_, "RobotPose", "echelon/robot_pose");
  dds_channel(plan_, "FormationPlan", "echelon/formation_plan");
  dds_channel(request_, "FormationRequest", "echelon/formation_request");
  dds_channel(status_, "FormationStatus", "echelon/formation_status");
  dds_channel(link_, "LinkStatus", "echelon/link_status");
  dds_channel(net_request_, "NetRequest", "echelon/net_request");
  dds_channel(net_status_, "NetStatus", "echelon/net_status");
  tf_.id = writer_.add_channel(writer_.add_schema("foxglove.FrameTransforms", "jsonschema",
                                                  embedded::kFrameTransformsSchema),
                               "/tf", "json");
  fleet_.id = writer_.add_channel(
      writer_.add_schema("foxglove.SceneUpdate", "jsonschema", embedded::kSceneUpdateSchema),
      "/fleet", "json");
  trajectory_.id = writer_.add_channel(
      writer_.add_schema("echelon.TrajectoryTick", "jsonschema", embedded::kTrajectoryTickSchema),
      "/echelon/trajectory", "json");
  const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
  // Lockstep files repeat byte for byte when the run does: no wall clock in them.
  mcap::Metadata run{{"scenario", sc.file},
                     {"mode", mode},
                     {"seed", std::to_string(sc.seed)},
                     {"robots", std::to_string(sc.run.robots.size())},
                     {"control_period_s", num(sc.run.control_period_s)},
                     {"echelon_version", kVersion},
                     {"time", "log and publish times are sim time, ns from t = 0"}};
  if (mode != "dds-lockstep") run["wall_clock_start_ns"] = std::to_string(wall);
  writer_.add_metadata("echelon.run", run);
  writer_.add_metadata("echelon.scenario", {{"yaml", sc.resolved_yaml}});
}

// A write error (a full disk) ends the MCAP recording, not the recorder: the error is logged
// once, the file keeps what was written before (echelon mcap recover mends it), and the CSV
// goes on.
void McapRecording::put(Channel& c, double t, const std::string& data) {
  guarded([&] { writer_.write(c.id, c.sequence++, ns(t), ns(t), data); });
}

void McapRecording::guarded(const std::function<void()>& call) {
  if (writer_.failed()) return;
  try {
    call();
  } catch (const std::exception& e) {  // a write error, or the compressor's
    log::error(
        "recorder: {}; the MCAP recording stops here (what was written is kept: echelon mcap "
        "recover mends it), the CSV goes on",
        e.what());
  }
}

void McapRecording::flush() {
  guarded([&] { writer_.close_chunk(); });
}

void McapRecording::tick(const msg::WorldState& world,
                         const std::map<std::uint32_t, msg::WheelTorque>& torques,
                         const std::map<std::uint32_t, msg::RobotPose>& poses,
                         const std::vector<experiment::TrajectoryRow>& rows) {
  const double t = world.t();
  put(world_, t, cdr<msg::WorldStatePubSubType>(world));
  for (const auto& [id, m] : torques) put(torque_, t, cdr<msg::WheelTorquePubSubType>(m));
  for (const auto& [id, m] : poses) put(pose_, t, cdr<msg::RobotPosePubSubType>(m));
  if (rows.empty()) return;
  std::string tf = R"({"transforms":[)";
  std::string traj = fmt::format(R"({{"tick":{},"t":{},"plan_epoch":{},"robots":[)", world.tick(),
                                 num(t), world.plan_epoch());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const char* sep = i ? "," : "";
    tf += fmt::format(
        R"({}{{"timestamp":{},"parent_frame_id":"world","child_frame_id":"robot_{}","translation":{},"rotation":{{"x":0,"y":0,"z":{},"w":{}}}}})",
        sep, stamp(t), r.robot, vec3(r.x_m, r.y_m, 0), num(std::sin(r.phi_rad / 2)),
        num(std::cos(r.phi_rad / 2)));
    traj += fmt::format(
        R"({}{{"robot":{},"x":{},"y":{},"phi":{},"speed":{},"yaw_rate":{},"wl":{},"wr":{},"x_d":{},"y_d":{},"error":{},"tau_l":{},"tau_r":{},"status":{},"safety":{},"safety_change":{}}})",
        sep, r.robot, num(r.x_m), num(r.y_m), num(r.phi_rad), num(r.speed_mps),
        num(r.yaw_rate_radps), num(r.wl_radps), num(r.wr_radps), num(r.x_d_m), num(r.y_d_m),
        num(r.error_m), num(r.tau_l_nm), num(r.tau_r_nm), r.status, r.safety,
        num(r.safety_change_nm));
  }
  put(tf_, t, tf + "]}");
  // The scene at 10 Hz: the outlines ride on /tf (every tick); only colours, roles and the
  // desired positions come from it.
  if (world.tick() % scene_every_ == 0) scene(rows, torques, t);
  put(trajectory_, t, traj + "]}");
}

void McapRecording::scene(const std::vector<experiment::TrajectoryRow>& rows,
                          const std::map<std::uint32_t, msg::WheelTorque>& torques, double t) {
  std::map<std::uint32_t, const experiment::TrajectoryRow*> by_id;
  for (const auto& r : rows) by_id[r.robot] = &r;
  std::string out = R"({"deletions":[],"entities":[)";
  const auto entity = [&](const std::string& frame, const std::string& id, bool locked,
                          const std::string& metadata, const std::string& cubes,
                          const std::string& arrows, const std::string& spheres,
                          const std::string& lines, const std::string& texts) {
    out += fmt::format(
        R"({}{{"timestamp":{},"frame_id":"{}","id":"{}","lifetime":{{"sec":0,"nsec":0}},"frame_locked":{},"metadata":[{}],"arrows":[{}],"cubes":[{}],"spheres":[{}],"cylinders":[],"lines":[{}],"triangles":[],"texts":[{}],"models":[]}})",
        out.back() == '[' ? "" : ",", stamp(t), frame, id, locked, metadata, arrows, cubes, spheres,
        lines, texts);
  };
  const auto line = [&](double x0, double y0, double x1, double y1, double z, double width,
                        const std::string& c) {
    return fmt::format(
        R"({{"type":2,"pose":{},"thickness":{},"scale_invariant":true,"points":[{},{}],"color":{},"colors":[],"indices":[]}})",
        pose(0, 0, 0, 0), width, vec3(x0, y0, z), vec3(x1, y1, z), c);
  };
  for (const auto& r : rows) {
    const auto q = torques.find(r.robot);
    // The role its agent reports (0 leader, 1 follower, 2 unassigned); no command: lost.
    const int role = q == torques.end() ? -1 : q->second.role();
    const char* role_name = role == 0   ? "leader"
                            : role == 1 ? "follower"
                            : role == 2 ? "unassigned"
                                        : "lost";
    const std::string body = r.status != 0 ? color(0.9, 0.1, 0.1, 0.85)  // braking or silent
                             : role == 0   ? color(0.95, 0.55, 0.1, 0.85)
                             : role == 1   ? color(0.2, 0.45, 0.9, 0.85)
                                           : color(0.6, 0.6, 0.6, 0.6);
    // The robot, in its own frame (robot_N of /tf): it moves with every transform.
    const std::string frame = fmt::format("robot_{}", r.robot);
    entity(
        frame, frame, true,
        fmt::format(R"({{"key":"role","value":"{}"}},{{"key":"error_m","value":"{}"}})", role_name,
                    num(r.error_m)),
        fmt::format(R"({{"pose":{},"size":{},"color":{}}})", pose(0, 0, kHeight / 2, 0),
                    vec3(footprint_.length_m, footprint_.width_m, kHeight), body),
        fmt::format(
            R"({{"pose":{},"shaft_length":{},"shaft_diameter":0.1,"head_length":0.3,"head_diameter":0.25,"color":{}}})",
            pose(0, 0, kHeight + 0.05, 0), num(footprint_.length_m / 2), color(1, 1, 1, 0.9)),
        "", "",
        fmt::format(
            R"({{"pose":{},"billboard":true,"font_size":14,"scale_invariant":true,"color":{},"text":"{} {}"}})",
            pose(0, 0, kHeight + 0.6, 0), color(1, 1, 1, 1), r.robot, role_name));
    // Where a follower should be, the way there, and the robot it keeps station on.
    if (role != 1) continue;
    std::string lines = line(r.x_m, r.y_m, r.x_d_m, r.y_d_m, 0.05, 2, color(0.2, 0.8, 0.3, 0.9));
    if (const auto ref = by_id.find(q->second.reference_id()); ref != by_id.end()) {
      lines += ',';
      lines += line(r.x_m, r.y_m, ref->second->x_m, ref->second->y_m, kHeight, 1,
                    color(0.5, 0.5, 0.5, 0.8));
    }
    entity("world", frame + "/desired", false, "", "", "",
           fmt::format(R"({{"pose":{},"size":{},"color":{}}})", pose(r.x_d_m, r.y_d_m, 0.05, 0),
                       vec3(0.3, 0.3, 0.1), color(0.2, 0.8, 0.3, 0.9)),
           lines, "");
  }
  put(fleet_, t, out + "]}");
}

void McapRecording::request(const msg::FormationRequest& m, double t) {
  put(request_, t, cdr<msg::FormationRequestPubSubType>(m));
}
void McapRecording::status(const msg::FormationStatus& m, double t) {
  put(status_, t, cdr<msg::FormationStatusPubSubType>(m));
}
void McapRecording::link(const msg::LinkStatus& m, double t) {
  put(link_, t, cdr<msg::LinkStatusPubSubType>(m));
}
void McapRecording::net_request(const msg::NetRequest& m, double t) {
  put(net_request_, t, cdr<msg::NetRequestPubSubType>(m));
}
void McapRecording::net_status(const msg::NetStatus& m, double t) {
  put(net_status_, t, cdr<msg::NetStatusPubSubType>(m));
}
void McapRecording::plan(const msg::FormationPlan& m, double t) {
  put(plan_, t, cdr<msg::FormationPlanPubSubType>(m));
}

void McapRecording::close() {
  guarded([&] { writer_.close(); });
}

}  // namespace echelon::service
