// Adapters between the pure cores' values and the DDS messages (the only place that knows both).
#pragma once

#include "echelon.h"
#include "echelon/common/results.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon::convert {

msg::RobotState to_msg(std::uint32_t id, std::uint64_t tick, double t, const sim::RobotModel& model,
                       const sim::RobotState& state, const sim::CommandCounters& counters);
control::RobotMeasurement to_measurement(const msg::RobotState& m);

msg::FormationPlan to_msg(const formation::Plan& plan);
formation::Plan from_msg(const msg::FormationPlan& m);

// `t`: the sample's sim time; sent_ns: the wall clock when it is written.
msg::RobotPose to_msg(const formation::PoseSample& pose, double t, std::int64_t sent_ns);
formation::PoseSample from_msg(const msg::RobotPose& m);

results::LinkReport from_msg(const msg::LinkStatus& m);

msg::PoseArrival to_msg(const formation::Arrival& a);

}  // namespace echelon::convert
