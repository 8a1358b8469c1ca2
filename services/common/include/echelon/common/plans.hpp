// Formation plans as the services receive them (reliable, transient local: a late joiner gets
// every plan the manager has published).
#pragma once

#include <chrono>
#include <cstddef>
#include <vector>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::plans {

// Moves what has arrived into `plans`, once per epoch (a plan may come from the manager and
// again from the simulator, which keeps every plan for those who join late); returns how many
// were new (they are the last ones in `plans`). A plan the fleet cannot use (inbound.hpp) is
// refused and counted, never taken.
std::size_t take(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
                 const inbound::Bounds& bounds, inbound::Refusals& refusals);
// The same for observers that may not know the run: without bounds (null) nothing is checked.
std::size_t take(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
                 const inbound::Bounds* bounds, inbound::Refusals& refusals);

// Waits until at least `expected` plans are in (the scenario's schedule); false on timeout or
// stop.
bool wait_for(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
              std::size_t expected, std::chrono::milliseconds timeout,
              const inbound::Bounds& bounds, inbound::Refusals& refusals);

}  // namespace echelon::plans
