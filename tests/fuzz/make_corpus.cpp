// Writes the binary seeds of fuzz_samples and fuzz_request (committed in corpus/): real
// samples of a short in-process run of scenarios/line-to-column.yaml, serialized as the
// middleware serializes them, and a few operator requests. Run it again when the IDL changes:
//   build/tests/fuzz/fuzz_make_corpus tests/fuzz/corpus
#include <filesystem>
#include <fstream>
#include <vector>

#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/fleet.hpp"
#include "echelonPubSubTypes.h"

namespace {

using namespace echelon;
using Record = std::vector<std::uint8_t>;

template <typename PubSub, typename T>
void append(Record& out, std::uint8_t topic, T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  type.serialize(&sample, &payload);
  out.push_back(topic);
  out.push_back(static_cast<std::uint8_t>(payload.length & 0xff));
  out.push_back(static_cast<std::uint8_t>(payload.length >> 8));
  out.insert(out.end(), payload.data, payload.data + payload.length);
}

void write(const std::filesystem::path& file, const Record& r) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(r.data()), static_cast<std::streamsize>(r.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path dir = argv[1];
  const Scenario sc = load_scenario(ECHELON_SOURCE_DIR "/scenarios/line-to-column.yaml");
  experiment::Fleet fleet(sc.run);
  // samples: the plans, then per tick a world sample and robot 0's and 2's poses, robot 1's torque.
  Record run, plans_only;
  for (const auto& p : sc.run.plans) {
    msg::FormationPlan m = convert::to_msg(p);
    append<msg::FormationPlanPubSubType>(run, 1, m);
    append<msg::FormationPlanPubSubType>(plans_only, 1, m);
  }
  for (std::uint64_t k = 0; k < 30; ++k) {
    const double t = fleet.time(k);
    msg::WorldState w;
    w.tick(k);
    w.t(t);
    w.plan_epoch(sc.run.plans.front().epoch);
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      w.robots().push_back(convert::to_msg(fleet.id(i), k, t, fleet.world().model(i),
                                           fleet.world().state(i), fleet.world().counters(i)));
      if (fleet.id(i) == 1) continue;
      formation::PoseSample pose;
      pose.robot = fleet.id(i);
      pose.tick = k;
      pose.state = fleet.measurement(i);
      msg::RobotPose m = convert::to_msg(pose, t, 0);
      m.seq(k);
      append<msg::RobotPosePubSubType>(run, 0, m);
    }
    append<msg::WorldStatePubSubType>(run, 2, w);
    msg::WheelTorque tq;
    tq.robot_id(1);
    tq.tick(k);
    tq.tau_l(1.0);
    tq.tau_r(1.5);
    append<msg::WheelTorquePubSubType>(run, 3, tq);
    fleet.set_torque(1, sim::WheelTorque{1.0, 1.5});
    fleet.step();
  }
  msg::LinkStatus link;
  link.from_id(0);
  link.to_id(1);
  link.model("sim");
  append<msg::LinkStatusPubSubType>(run, 4, link);
  msg::FormationRequest req;
  req.request_id(1);
  req.client("op");
  req.command("set");
  req.shape("column");
  req.at_time(-1.0);
  append<msg::FormationRequestPubSubType>(run, 5, req);
  write(dir / "samples" / "run", run);
  write(dir / "samples" / "plans", plans_only);

  // request: bytes as fuzz_request reads them (command, shape, time, client, id, time step).
  const Record set_now = {1, 1, 0, 0, 2, 0, 1, 5};   // set, a shape, -1 (now)
  const Record set_at = {1, 1, 1, 2, 200, 1, 3, 2};  // set at 20 s
  const Record list_and_repeat = {0, 1, 0, 3, 2, 1, 0, 0, 0, 1, 0, 3, 2, 1, 0, 0};
  write(dir / "request" / "set_now", set_now);
  write(dir / "request" / "set_at", set_at);
  write(dir / "request" / "list_and_repeat", list_and_repeat);
  return 0;
}
