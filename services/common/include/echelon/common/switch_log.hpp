// How a robot's formation switch went (formation::Decision::switched), logged the same way by
// the robot service and the in-process run.
#pragma once

#include <cstdint>

#include "echelon/formation/agent.hpp"

namespace echelon::log {

// Nothing when the decision reports no switch.
void switch_outcome(std::uint32_t robot, const formation::Plan& plan, double t,
                    const formation::Decision& d);

}  // namespace echelon::log
