#include "ros2_bridge.hpp"

#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <thread>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/operator_client.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/metrics.hpp"
#include "ros2_interfaces.h"
#include "ros2_interfacesPubSubTypes.h"
#include "ros2_messages.hpp"

namespace echelon::ros2 {

namespace {

using Clock = std::chrono::steady_clock;

// A ROS 2 request's reason to be refused, or nothing (the monitor's checks, for ROS's fields).
std::optional<std::string> check_request(const echelon_msgs::msg::FormationRequest& r) {
  static const std::regex shape_name(R"(^[A-Za-z0-9_.-]{1,63}$)");
  if (!std::regex_match(r.shape(), shape_name))
    return "shape: a formation's name (letters, digits, '_', '-', '.'; at most 63)";
  if (!std::isfinite(r.at_time()))
    return "at_time: must be a finite sim time in s (0: as soon as possible)";
  return std::nullopt;
}

// ROS 2's side: its own participant when ROS 2 lives on another domain than the fleet.
struct RosSide {
  std::unique_ptr<dds::Participant> own;
  dds::Participant* p = nullptr;
  dds::fdds::Topic* odom = nullptr;
  dds::fdds::DataWriter* tf = nullptr;
  dds::fdds::DataWriter* clock = nullptr;
  dds::fdds::DataWriter* markers = nullptr;
  dds::fdds::DataWriter* status = nullptr;
  std::map<std::uint32_t, dds::fdds::DataWriter*> odom_writers;

  dds::fdds::DataWriter* odom_writer(std::uint32_t id) {
    auto& w = odom_writers[id];
    if (!w)
      w = p->writer(p->topic<nav_msgs::msg::OdometryPubSubType>(odom_topic(id)),
                    dds::profile(dds::kRos2Odom));
    return w;
  }
};

}  // namespace

int run(const Options& o) {
  formation::Footprint footprint;
  std::uint32_t leader_id = 0;
  std::shared_ptr<const control::ReferencePath> path;
  std::optional<Scenario> sc;
  if (!o.scenario.empty()) {
    sc = load_scenario(o.scenario);
    footprint = sc->metrics.footprint;
    leader_id = sc->run.leader_id;
    path = sc->run.path;
  }
  const std::string profiles = dds::profiles_file(o.qos);
  // Inboxes outlive the participants (their listeners run until they are deleted).
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::WheelTorque> torques;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  dds::Inbox<echelon_msgs::msg::FormationRequest> requests;
  operator_client::Client client(o.domain, profiles, "echelon.ros2_bridge",
                                 operator_client::unique_name("ros2-bridge"),
                                 dds::late_participant_id());
  auto& fleet = client.participant();
  fleet.reader(client.topics().world, dds::profile(dds::kWorld, dds::Mode::kObserver), &states);
  fleet.reader(client.topics().torque, dds::profile(dds::kTorque, dds::Mode::kObserver), &torques,
               dds::kAllRobotsPartition);
  fleet.reader(client.topics().plan, dds::profile(dds::kPlan), &plan_inbox);

  RosSide ros;
  const std::uint32_t ros_domain =
      o.ros_domain < 0 ? o.domain : static_cast<std::uint32_t>(o.ros_domain);
  // A fleet under DDS Security has a secure ROS side too, unless told otherwise: plain ROS 2
  // nodes (not enrolled in the fleet's PKI) then read nothing. --ros-plain gives them a domain
  // of their own without security: whatever runs there reads the fleet in clear and may request
  // switches, which the bridge forwards with the operator's identity.
  if (o.ros_plain && ros_domain == o.domain)
    throw InputError("--ros-plain needs --ros-domain, another domain than the fleet's " +
                     std::to_string(o.domain) +
                     " (a participant is secure or plain, and the fleet's domain is secure)");
  if (ros_domain != o.domain)
    ros.own = std::make_unique<dds::Participant>(ros_domain, profiles, "echelon.ros2_bridge",
                                                 nullptr, dds::late_participant_id(1), o.ros_plain);
  if (o.ros_plain && !dds::security_dir().empty())
    log::warn(
        "ros2-bridge: the ROS 2 side (domain {}) is without DDS Security (--ros-plain): anything "
        "on "
        "that domain reads the fleet in clear and may request formation switches",
        ros_domain);
  ros.p = ros.own ? ros.own.get() : &fleet;
  ros.tf = ros.p->writer(ros.p->topic<tf2_msgs::msg::TFMessagePubSubType>(dds::kRos2Tf.topic),
                         dds::profile(dds::kRos2Tf));
  ros.clock =
      ros.p->writer(ros.p->topic<rosgraph_msgs::msg::ClockPubSubType>(dds::kRos2Clock.topic),
                    dds::profile(dds::kRos2Clock));
  ros.markers = ros.p->writer(
      ros.p->topic<visualization_msgs::msg::MarkerArrayPubSubType>(dds::kRos2Markers.topic),
      dds::profile(dds::kRos2Markers));
  ros.status = ros.p->writer(
      ros.p->topic<echelon_msgs::msg::FormationStatusPubSubType>(dds::kRos2Status.topic),
      dds::profile(dds::kRos2Status));
  ros.p->reader(
      ros.p->topic<echelon_msgs::msg::FormationRequestPubSubType>(dds::kRos2Request.topic),
      dds::profile(dds::kRos2Request), &requests);
  log::info(
      "ros2-bridge: fleet on domain {}, ROS 2 on domain {} (rt/robot_N/odom, rt/tf, rt/clock, {}; "
      "requests on {})",
      o.domain, ros_domain, dds::kRos2Markers.topic, dds::kRos2Request.topic);

  const std::optional<inbound::Bounds> bounds =
      sc ? std::optional(inbound::Bounds::of(*sc)) : std::nullopt;
  inbound::Refusals refusals("ros2-bridge");
  const auto refused = [&](const auto& sample, const char* topic) {
    if (!bounds) return false;
    const auto problem = inbound::check(sample, *bounds);
    if (problem) refusals.add(topic, *problem);
    return problem.has_value();
  };

  // Requests wait for the manager's answer (up to --timeout): on a thread of their own, so that
  // the poses keep flowing meanwhile.
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000));
  // A request sent again (same writer, same request_id: a ROS 2 node that resends until it is
  // answered) is answered again, not applied twice; request_id 0 (left unset) is never taken
  // for a repeat.
  std::thread desk([&] {
    std::vector<dds::Inbox<echelon_msgs::msg::FormationRequest>::Item> got;
    std::map<std::pair<dds::fdds::InstanceHandle_t, std::uint32_t>,
             echelon_msgs::msg::FormationStatus>
        answered;
    std::deque<std::pair<dds::fdds::InstanceHandle_t, std::uint32_t>> order;
    while (!dds::g_stop) {
      got.clear();
      requests.drain(got, std::chrono::milliseconds(100));
      for (const auto& item : got) {
        const auto& r = item.data;
        const auto key = std::pair{item.publication, r.request_id()};
        if (r.request_id() != 0)
          if (const auto it = answered.find(key); it != answered.end()) {
            ros.status->write(&it->second);
            continue;
          }
        echelon_msgs::msg::FormationStatus answer;
        answer.request_id(r.request_id());
        if (const auto problem = check_request(r)) {
          refusals.add(dds::kRos2Request.topic, *problem);
          answer.reason(*problem);
        } else {
          using Outcome = operator_client::FormationAnswer::Outcome;
          const auto a =
              client.formation("set", r.shape(), r.at_time() > 0 ? r.at_time() : -1, timeout);
          if (a.outcome == Outcome::kNoManager)
            answer.reason("no formation manager on the domain");
          else if (a.outcome == Outcome::kNoAnswer)
            answer.reason("the manager did not answer in time");
          else {
            answer.accepted(a.status.accepted());
            answer.reason(a.status.reason().to_string());
            answer.epoch(a.status.epoch());
          }
        }
        log::info("ros2-bridge: request {} ({}): {} ({})", r.request_id(), r.shape(),
                  answer.accepted() ? "accepted" : "refused", answer.reason());
        ros.status->write(&answer);
        if (r.request_id() == 0) continue;
        answered[key] = answer;
        order.push_back(key);
        if (order.size() > 1024) answered.erase(order.front()), order.pop_front();
      }
    }
  });

  // The desk thread must be joined however this function ends (a writer that cannot be
  // created throws): a joinable thread's destructor would end the process.
  struct Join {
    std::thread& t;
    ~Join() {
      dds::g_stop = true;
      if (t.joinable()) t.join();
    }
  } join_desk{desk};

  const Frames frames{o.fixed_frame};
  std::vector<dds::Inbox<msg::WorldState>::Item> si;
  std::vector<dds::Inbox<msg::WheelTorque>::Item> ti;
  std::vector<formation::Plan> plans;
  std::map<std::uint32_t, std::pair<RobotRole, Clock::time_point>> heard;
  std::optional<msg::WorldState> newest;
  bool fresh = false;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / o.max_rate_hz));
  const auto marker_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / o.markers_hz));
  auto last_pub = Clock::time_point{}, last_markers = Clock::time_point{};
  std::uint64_t published = 0;
  while (!dds::g_stop) {
    si.clear(), ti.clear();
    states.drain(si, std::chrono::milliseconds(20));
    torques.drain(ti, std::chrono::microseconds(0));
    plans::take(plan_inbox, plans, bounds ? &*bounds : nullptr, refusals);
    const auto now = Clock::now();
    for (const auto& w : si)
      // Best effort: samples may come out of order, and the newest tick wins; a tick far behind
      // is a new run on the domain (from tick 0), not a late sample.
      if (!refused(w.data, "echelon/world") &&
          (!newest || w.data.tick() > newest->tick() || newest->tick() - w.data.tick() > 100))
        newest = w.data, fresh = true;
    for (const auto& t : ti)
      if (!refused(t.data, "echelon/torque"))
        heard[t.data.robot_id()] = {{t.data.robot_id(), t.data.role(), t.data.reference_id(),
                                     t.data.status() != experiment::kNoCommandStatus},
                                    now};
    if (!newest) continue;
    std::vector<RobotState> robots;
    for (const auto& r : newest->robots())
      robots.push_back({r.robot_id(), r.x(), r.y(), r.phi(), r.speed(), r.yaw_rate()});
    const double t = newest->t();
    if (fresh && now - last_pub >= period) {
      last_pub = now, fresh = false;
      for (const auto& r : robots) {
        auto odom = odometry(r, t, frames);
        ros.odom_writer(r.id)->write(&odom);
      }
      auto tf = transforms(robots, t, frames);
      ros.tf->write(&tf);
      rosgraph_msgs::msg::Clock c;
      c.clock_(stamp(t));
      ros.clock->write(&c);
      ++published;
    }
    if (now - last_markers >= marker_period) {
      last_markers = now;
      std::vector<RobotRole> roles;
      for (const auto& [id, h] : heard) {
        roles.push_back(h.first);
        // Alive: its agent commanded within 2 s, as the monitor has it.
        roles.back().alive = h.first.alive && now - h.second < std::chrono::seconds(2);
      }
      auto m = markers(robots, roles, t, formation::plan_with_epoch(plans, newest->plan_epoch()),
                       leader_id, path.get(), footprint, frames);
      ros.markers->write(&m);
    }
  }
  log::info("ros2-bridge: published {} ticks of odometry and transforms; stopping ({})", published,
            dds::stop_reason());
  refusals.log_totals();
  return 130;  // it runs until stopped (Ctrl-C, SIGTERM), as the monitor does
}

}  // namespace echelon::ros2
