#include "echelon/common/switch_log.hpp"

#include "echelon/common/log.hpp"

namespace echelon::log {

void switch_outcome(std::uint32_t robot, const formation::Plan& plan, double t,
                    const formation::Decision& d) {
  using S = formation::Decision::Switch;
  switch (d.switched) {
    case S::kNone:
      return;
    case S::kPlanned:
      info(
          "robot {}: planned transition into '{}' (epoch {}) at t = {:.2f} s, clearance {:.2f} m: "
          "on its slot at t = {:.2f} s",
          robot, plan.shape, plan.epoch, t, d.plan_clearance_m, d.on_slot_s);
      return;
    case S::kReplanned:
      if (d.strayed_m < 0.0)
        info(
            "robot {}: replanned the transition into '{}' at t = {:.2f} s (asked, as robot {} "
            "told it): on its slot at t = {:.2f} s",
            robot, plan.shape, t, d.strayed_id, d.on_slot_s);
      else
        info(
            "robot {}: replanned the transition into '{}' at t = {:.2f} s (it was {:.2f} m off "
            "its path): on its slot at t = {:.2f} s",
            robot, plan.shape, t, d.strayed_m, d.on_slot_s);
      return;
    case S::kUnplanned:
      warn(
          "robot {}: no transition into '{}' keeps even the smallest clearance within the "
          "horizon; switching at once, as the paper's followers do",
          robot, plan.shape);
      return;
    case S::kNoInput:
      warn(
          "robot {}: not every robot's state at the switch into '{}' (epoch {}) arrived within "
          "the limit; switching at once, as the paper's followers do",
          robot, plan.shape, plan.epoch);
      return;
    case S::kMissedSwitchTick:
      warn(
          "robot {}: first saw plan '{}' (epoch {}) at t = {:.2f} s, after it took effect; "
          "not planning its way (the others planned from a tick it missed), switching at once as "
          "the paper's followers do",
          robot, plan.shape, plan.epoch, t);
      return;
  }
}

void fleet_event(const formation::Supervisor::Event& e) {
  using Kind = formation::Supervisor::Event::Kind;
  switch (e.kind) {
    case Kind::kLost:
      warn("robot {} lost at t = {:.2f} s: {}", e.robot, e.t_s, e.what);
      break;
    case Kind::kBack:
      info("robot {} back at t = {:.2f} s: {}", e.robot, e.t_s, e.what);
      break;
    case Kind::kPromoted:
      warn("robot {} promoted at t = {:.2f} s: {}", e.robot, e.t_s, e.what);
      break;
    case Kind::kReplanned:
      info("re-planned at t = {:.2f} s: {}", e.t_s, e.what);
      break;
    case Kind::kCannotReplan:
      error("cannot re-plan at t = {:.2f} s: {}", e.t_s, e.what);
      break;
  }
}

}  // namespace echelon::log
