// What a robot agent, the simulator and the manager do with samples off the wire, fed with
// arbitrary bytes: a sequence of records [topic byte][length, 2 bytes][CDR payload], each
// deserialized as the middleware would (the generated types' PubSubType), checked
// (echelon/common/inbound.hpp) and, if accepted, used as the services use it: poses and plans
// into robot 1's agent (a fuzzy follower with planned transitions), world samples decided on,
// torques applied to the simulated robot, requests to the manager's desk. Properties: nothing
// crashes or throws, every torque the agent decides is finite and within the motors' limit,
// and the simulated robot's state stays finite.
#include <cmath>
#include <cstdio>
#include <vector>

#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/guarded_type.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/fleet.hpp"
#include "echelonPubSubTypes.h"
#include "fuzz_support.hpp"
#include "request_desk.hpp"

namespace {

using namespace echelon;

const Scenario& scenario() {
  static const Scenario sc = load_scenario(ECHELON_SOURCE_DIR "/scenarios/line-to-column.yaml");
  return sc;
}

// As the middleware does on receipt, with the type the services register (guarded_type.hpp):
// false when the bytes are not a sample of this type.
template <typename PubSub, typename T>
bool deserialize(const std::vector<std::uint8_t>& bytes, T& out) {
  dds::Guarded<PubSub> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Scenario& sc = scenario();
  const inbound::Bounds bounds = inbound::Bounds::of(sc);
  constexpr std::uint32_t kSelf = 1;
  const formation::AgentSpec* spec = nullptr;
  for (const auto& a : sc.run.agents)
    if (a.id == kSelf) spec = &a;
  formation::RobotAgent agent(*spec);
  formation::PeerView view(kSelf, bounds.robots, sc.run.network, sc.run.control_period_s);
  std::vector<formation::Plan> plans = sc.run.plans;
  experiment::Fleet fleet(sc.run);
  manager::RequestDesk desk(sc, 1);
  const double limit = bounds.max_torque_nm.at(kSelf) * (1.0 + 1e-9);
  std::int64_t done = -1;

  fuzz::Bytes in(data, size);
  while (!in.empty()) {
    const std::uint8_t topic = in.byte() % 6;
    const std::size_t length = in.byte() | (static_cast<std::size_t>(in.byte()) << 8);
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = 0; i < length && !in.empty(); ++i) bytes.push_back(in.byte());
    switch (topic) {
      case 0: {
        msg::RobotPose m;
        if (!deserialize<msg::RobotPosePubSubType>(bytes, m)) break;
        (void)inbound::latency_ms(0, m.sent_ns());
        if (inbound::check(m, bounds) || m.robot_id() == kSelf) break;
        view.receive(convert::from_msg(m));
        break;
      }
      case 1: {
        msg::FormationPlan m;
        if (!deserialize<msg::FormationPlanPubSubType>(bytes, m)) break;
        if (inbound::check(m, bounds) || formation::plan_with_epoch(plans, m.epoch())) break;
        plans.push_back(convert::from_msg(m));
        break;
      }
      case 2: {
        msg::WorldState m;
        if (!deserialize<msg::WorldStatePubSubType>(bytes, m)) break;
        if (inbound::check(m, bounds) || static_cast<std::int64_t>(m.tick()) <= done) break;
        const msg::RobotState* own = nullptr;
        for (const auto& r : m.robots())
          if (r.robot_id() == kSelf) own = &r;
        if (!own) break;
        view.advance(m.tick());
        const formation::Decision d =
            agent.decide(m.tick(), m.t(), sc.run.control_period_s, convert::to_measurement(*own),
                         view, formation::plan_with_epoch(plans, m.plan_epoch()));
        if (!std::isfinite(d.torque.left_nm) || !std::isfinite(d.torque.right_nm)) {
          const auto own_m = convert::to_measurement(*own);
          std::fprintf(
              stderr, "tick %llu t %g own (%g, %g, %g, %g, %g) plan %u status %s torque (%g, %g)\n",
              static_cast<unsigned long long>(m.tick()), m.t(), own_m.x_m, own_m.y_m,
              own_m.heading_rad, own_m.speed_mps, own_m.yaw_rate_radps, m.plan_epoch(),
              control::to_string(d.status), d.torque.left_nm, d.torque.right_nm);
        }
        ECHELON_FUZZ_REQUIRE(std::isfinite(d.torque.left_nm) && std::isfinite(d.torque.right_nm));
        ECHELON_FUZZ_REQUIRE(std::abs(d.torque.left_nm) <= limit &&
                             std::abs(d.torque.right_nm) <= limit);
        done = static_cast<std::int64_t>(m.tick());
        break;
      }
      case 3: {
        msg::WheelTorque m;
        if (!deserialize<msg::WheelTorquePubSubType>(bytes, m)) break;
        const bool usable =
            !inbound::check(m, bounds) && m.status() != experiment::kNoCommandStatus;
        for (std::size_t i = 0; i < fleet.size(); ++i)
          if (fleet.id(i) == m.robot_id())
            fleet.set_torque(
                i, usable ? std::optional<sim::WheelTorque>({m.tau_l(), m.tau_r()}) : std::nullopt);
        fleet.step();
        for (std::size_t i = 0; i < fleet.size(); ++i) {
          const auto s = fleet.measurement(i);
          ECHELON_FUZZ_REQUIRE(std::isfinite(s.x_m) && std::isfinite(s.y_m) &&
                               std::isfinite(s.heading_rad) && std::isfinite(s.speed_mps));
        }
        break;
      }
      case 4: {
        msg::LinkStatus m;
        if (!deserialize<msg::LinkStatusPubSubType>(bytes, m)) break;
        if (!inbound::check(m, bounds)) (void)convert::from_msg(m);
        break;
      }
      default: {
        msg::FormationRequest m;
        if (!deserialize<msg::FormationRequestPubSubType>(bytes, m)) break;
        (void)desk.handle({m.client().to_string(), m.request_id(), m.command().to_string(),
                           m.shape().to_string(), m.at_time()},
                          static_cast<double>(done + 1) * sc.run.control_period_s);
      }
    }
  }
  return 0;
}
