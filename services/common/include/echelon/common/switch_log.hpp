// How a robot's formation switch went (formation::Decision::switched), and what the fleet's
// supervisor did (losses, returns, promotions, re-plans), logged the same way over DDS and in
// process.
#pragma once

#include <cstdint>

#include "echelon/formation/agent.hpp"
#include "echelon/formation/supervisor.hpp"

namespace echelon::log {

// Nothing when the decision reports no switch.
void switch_outcome(std::uint32_t robot, const formation::Plan& plan, double t,
                    const formation::Decision& d);

void fleet_event(const formation::Supervisor::Event& e);

}  // namespace echelon::log
