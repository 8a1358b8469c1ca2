#include "echelon/common/plans.hpp"

#include <thread>

#include "echelon/common/convert.hpp"

namespace echelon::plans {

std::size_t take(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
                 const inbound::Bounds& bounds, inbound::Refusals& refusals) {
  return take(inbox, plans, &bounds, refusals);
}

std::size_t take(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
                 const inbound::Bounds* bounds, inbound::Refusals& refusals) {
  std::vector<dds::Inbox<msg::FormationPlan>::Item> items;
  inbox.drain(items, std::chrono::microseconds(0));
  std::size_t added = 0;
  for (const auto& it : items) {
    if (formation::plan_with_epoch(plans, it.data.epoch())) continue;
    formation::Plan plan = convert::from_msg(it.data);
    if (const auto problem = bounds ? formation::check_plan(plan, bounds->robots) : std::nullopt) {
      refusals.add("echelon/plan", "epoch " + std::to_string(it.data.epoch()) + ": " + *problem);
      continue;
    }
    plans.push_back(std::move(plan));
    ++added;
  }
  return added;
}

bool wait_for(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
              std::size_t expected, std::chrono::milliseconds timeout,
              const inbound::Bounds& bounds, inbound::Refusals& refusals) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (plans.size() < expected && std::chrono::steady_clock::now() < end && !dds::g_stop) {
    take(inbox, plans, bounds, refusals);
    if (plans.size() < expected) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return plans.size() >= expected;
}

}  // namespace echelon::plans
