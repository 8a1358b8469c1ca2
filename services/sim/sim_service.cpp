// echelon sim: owns the world of robots, publishes every robot's state each tick (one world
// sample) and applies the torques it receives. Lockstep: a tick is stepped only when every live
// robot's torque for it has arrived. Real time: ticks follow the wall clock and the newest torque
// within its lifespan is applied (zero otherwise).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "echelon.h"
#include "echelon/common/checkpoint.hpp"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"
#include "echelon/common/switch_log.hpp"
#include "echelon/experiment/fleet.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::service {

namespace {

using Clock = std::chrono::steady_clock;

struct Command {
  std::uint64_t tick = 0;
  double tau_l = 0.0, tau_r = 0.0;
  bool valid = false;  // an answer for `tick` came
  bool usable = true;  // false: it was refused (it answers the tick, nothing is applied)
  bool posed = true;   // its agent decided the tick, so sent its peers its pose (not silent)
};

// The robots' torques as they arrive, kept in the middleware's listener thread: the newest
// command of each robot and whether its agent is live. The simulator's loop is woken once per
// tick, when every live robot has answered the tick it waits for, not once per robot.
class TorqueBoard : public dds::fdds::DataReaderListener {
 public:
  // final_tick: the run's last tick; a robot that has answered it and goes is done, not lost.
  TorqueBoard(const std::vector<experiment::RobotSetup>& robots, std::uint64_t final_tick,
              const inbound::Bounds& bounds)
      : robots_(robots),
        final_tick_(final_tick),
        bounds_(bounds),
        latest_(robots.size()),
        last_usable_(robots.size()),
        live_(robots.size(), true),
        refused_(robots.size(), 0) {
    for (std::size_t i = 0; i < robots.size(); ++i) index_[robots[i].id] = i;
  }

  void on_data_available(dds::fdds::DataReader* reader) override {
    msg::WheelTorque t;
    dds::fdds::SampleInfo info;
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&t, &info) == dds::ReturnCode::RETCODE_OK) {
      if (!info.valid_data || !dds::admitted(t, info.publication_handle)) continue;
      const auto it = index_.find(t.robot_id());
      if (it == index_.end()) continue;  // a stranger on our domain
      const std::size_t i = it->second;
      publisher_of_[info.publication_handle] = i;
      // Never applied: a torque that is not a number or beyond the motors' limit (inbound.hpp).
      // The robot gets what its drivers do without a command (zero, then the brake).
      // Status 255: an agent that says it has no command (faults.silent): it answers the tick,
      // its drivers get nothing.
      const bool none = t.status() == experiment::kNoCommandStatus;
      const auto problem = inbound::check(t, bounds_);
      const bool usable = !none && !problem;
      if (problem && refused_[i]++ == 0)
        log::warn(
            "robot {}: refused its torque ({}, {}) N m for tick {}: {} (counted; the first "
            "is logged)",
            t.robot_id(), t.tau_l(), t.tau_r(), t.tick(), *problem);
      if (!live_[i]) {
        live_[i] = true;
        log::info("robot {} is back", t.robot_id());
      }
      // A lockstep torque for a tick not yet published cannot exist; in real time every
      // newer command replaces the older.
      Command& c = latest_[i];
      if (t.tick() <= awaited_ && (!c.valid || t.tick() >= c.tick))
        c = {t.tick(), t.tau_l(), t.tau_r(), true, usable, !none};
      if (usable) last_usable_[i] = Clock::now();
    }
    if (complete()) cv_.notify_all();
  }

  void on_subscription_matched(dds::fdds::DataReader*,
                               const dds::fdds::SubscriptionMatchedStatus& status) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = status.current_count;
    if (status.current_count_change < 0) {
      const auto it = publisher_of_.find(status.last_publication_handle);
      if (it != publisher_of_.end() && live_[it->second]) {
        live_[it->second] = false;
        const Command& c = latest_[it->second];
        if (c.valid && c.tick >= final_tick_)
          log::debug("robot {} finished", robots_[it->second].id);
        else
          log::warn("robot {} left: zero torque from now on", robots_[it->second].id);
      }
    }
    cv_.notify_all();
  }

  int matched() {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

  // Torques of ticks up to k are accepted from now on (call before publishing tick k).
  void expect(std::uint64_t k) {
    std::lock_guard<std::mutex> lock(mutex_);
    awaited_ = k;
  }

  // Lockstep: waits until every live robot has answered the awaited tick. On timeout the
  // silent robots are taken for dead (zero torque until they answer again); false then.
  bool wait_complete(Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (cv_.wait_until(lock, deadline, [&] { return complete() || dds::g_stop.load(); }))
      return complete();
    for (std::size_t i = 0; i < live_.size(); ++i)
      if (live_[i] && !answered(i)) {
        live_[i] = false;
        log::warn("robot {} sent no torque for tick {} within the dead-robot timeout: zero torque",
                  robots_[i].id, awaited_);
      }
    return false;
  }

  // Robot i's command over the awaited tick: lockstep, its answer to this tick if it is live;
  // real time, its newest command within the lifespan. None otherwise.
  std::optional<sim::WheelTorque> command(std::size_t i, bool lockstep,
                                          std::uint64_t lifespan_ticks) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Command& c = latest_[i];
    const bool fresh =
        lockstep ? live_[i] && answered(i) : c.valid && awaited_ - c.tick <= lifespan_ticks;
    if (!fresh || !c.usable) return std::nullopt;
    return sim::WheelTorque{c.tau_l, c.tau_r};
  }

  // Real time: each robot's silence on the wall clock, seconds since its last usable command
  // came (since `start` for one that has sent none yet), into `out` (robot order). A robot
  // heard from within the last two ticks' wall time is commanding: 0, as the drivers say of a
  // robot whose command is applied (the supervisor's "back").
  void wall_silence(Clock::time_point start, double tick_wall_s, std::vector<double>& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    out.resize(latest_.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double s =
          std::chrono::duration<double>(now - std::max(start, last_usable_[i])).count();
      out[i] = s <= 2.0 * tick_wall_s ? 0.0 : s;
    }
  }

  // Whether robot i's agent decided the awaited tick, and so sent its pose sample of it (the
  // radio channel carries it). In real time only if its command has come by now.
  bool posed(std::size_t i) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answered(i) && latest_[i].posed;
  }

  std::uint64_t refused(std::size_t i) {
    std::lock_guard<std::mutex> lock(mutex_);
    return refused_[i];
  }

 private:
  bool answered(std::size_t i) const { return latest_[i].valid && latest_[i].tick == awaited_; }
  bool complete() const {
    for (std::size_t i = 0; i < live_.size(); ++i)
      if (live_[i] && !answered(i)) return false;
    return true;
  }

  const std::vector<experiment::RobotSetup>& robots_;
  const std::uint64_t final_tick_;
  const inbound::Bounds& bounds_;
  std::map<std::uint32_t, std::size_t> index_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Command> latest_;
  std::vector<Clock::time_point> last_usable_;
  std::vector<bool> live_;
  std::vector<std::uint64_t> refused_;  // torques not applied (not finite, beyond the limit)
  std::map<dds::fdds::InstanceHandle_t, std::size_t> publisher_of_;
  std::uint64_t awaited_ = 0;
  int matched_ = 0;
};

}  // namespace

int run_sim(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  if (const auto why = too_large_for_dds(sc)) throw InputError(o.scenario + ": " + *why);
  const auto& robots = sc.run.robots;
  const std::size_t n = robots.size();
  // The same tick object as the in-process runner: world, plan schedule, tick arithmetic.
  experiment::Fleet fleet(sc.run);
  fleet.plans().clear();  // the schedule comes from the manager, with the runtime plans
  // A restarted simulator (--resume): the tick object as it was at the start of the newest
  // checkpointed tick, its plans with it; the agents are waiting for that tick (checkpoint.hpp).
  std::uint64_t first_tick = 0;
  if (o.resume) {
    const auto cp = checkpoint::read_newest(o.checkpoint_dir);
    if (!cp) {
      log::error("--resume: no whole checkpoint in {}", o.checkpoint_dir);
      return 1;
    }
    fleet.restore(*cp);
    first_tick = cp->tick;
    log::warn(
        "simulator restarted: resuming from its checkpoint of tick {} (t = {:.2f} s), {} plan(s)",
        first_tick, fleet.time(first_tick), fleet.plans().size());
  }
  std::optional<checkpoint::Writer> checkpoints;
  if (!o.checkpoint_dir.empty()) checkpoints.emplace(o.checkpoint_dir);

  const bool lockstep = sc.mode == TimingMode::kLockstep;
  // Listeners outlive the participant: they may run until it is deleted.
  const std::uint64_t ticks = fleet.final_tick();
  const inbound::Bounds bounds = inbound::Bounds::of(sc);
  inbound::Refusals refusals("simulator");
  TorqueBoard torques(robots, ticks, bounds);
  dds::Inbox<msg::FormationPlan> plan_inbox;
  dds::Inbox<msg::ServiceReady> ready_inbox;
  // Restarted: ports of its own, not the dead simulator's (dds.hpp).
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.sim", nullptr,
                     o.resume ? dds::late_participant_id() : -1);
  const auto topics = dds::make_topics(p);
  const dds::Mode mode = lockstep ? dds::Mode::kLockstep : dds::Mode::kRealtime;
  auto* writer = p.writer(topics.world, dds::profile(dds::kWorld, mode));
  p.reader(topics.torque, dds::profile(dds::kTorque, mode), &torques, dds::kAllRobotsPartition);
  p.reader(topics.plan, dds::profile(dds::kPlan), &plan_inbox);
  // Plans of the supervisor (robot loss, failover): the simulator makes them at the tick the
  // rule fires, so the same tick in every run, and names them in the world sample from then on.
  auto* plan_writer = p.writer(topics.plan, dds::profile(dds::kPlan));
  p.reader(topics.ready, dds::profile(dds::kReady), &ready_inbox, dds::kEveryPartition);
  auto* finished_word = ready::speaker(p, topics, ready::kSimFinished);

  // Start when every robot, the recorder and the manager listen (states are volatile: a reader
  // that matches late misses tick 0), and every robot's torque writer is up.
  const int readers = static_cast<int>(n) + o.extra_state_readers;
  // Resumed: the services are up already (a robot that died meanwhile may not be: it is waited
  // for as at any tick, then taken for dead).
  const auto timeout =
      std::chrono::milliseconds(static_cast<int>((o.resume ? 5.0 : o.startup_timeout_s) * 1000));
  if (!dds::Participant::wait_for_readers(writer, readers, timeout) && !o.resume) {
    log::error("only some of the {} expected state readers appeared within {} s", readers,
               o.startup_timeout_s);
    return 1;
  }
  const auto start_deadline = Clock::now() + timeout;
  while (torques.matched() < static_cast<int>(n) && Clock::now() < start_deadline && !dds::g_stop)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (torques.matched() < static_cast<int>(n) && o.resume) {
    log::warn("resumed with {} of {} robot agents", torques.matched(), n);
  } else if (torques.matched() < static_cast<int>(n)) {
    log::error("only {} of {} robot agents appeared within {} s", torques.matched(), n,
               o.startup_timeout_s);
    return 1;
  }
  // The simulator names the plan in force in every world sample: it needs the schedule first.
  if (!o.resume &&
      !plans::wait_for(plan_inbox, fleet.plans(), sc.run.plans.size(), timeout, bounds, refusals)) {
    log::error("the formation plans did not arrive within {} s (is the manager up?)",
               o.startup_timeout_s);
    return 1;
  }
  for (const auto& plan : fleet.plans()) {
    msg::FormationPlan m = convert::to_msg(plan);
    plan_writer->write(&m);
  }

  // ... and when each of them hears the world writer (ServiceReady): a best-effort reader that
  // does not know the writer yet drops tick 0 and what follows (the real-time run's empty
  // recording, issue 19).
  // (Resumed: what the services said of the dead simulator's writer is still on the topic and
  // tells nothing of this one's; it gives their readers a moment instead, and in lockstep the
  // reliable world writer resends what a reader that did not know it yet dropped.)
  // Only the names of this run's services count: any other (a word of another form, or one
  // nobody would say) cannot make up for one missing.
  std::set<std::string> ready_names, expected_names{"echelon.manager", "echelon.recorder"};
  for (const auto& r : robots) expected_names.insert("echelon.robot." + std::to_string(r.id));
  if (o.resume)
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  else if (!ready::wait_for(ready_inbox, static_cast<std::size_t>(readers), timeout, ready_names,
                            expected_names)) {
    std::string who;
    for (const auto& s : ready_names) who += (who.empty() ? "" : ", ") + s;
    log::error("only {} of the {} expected services said they hear the simulator within {} s ({})",
               ready_names.size(), readers, o.startup_timeout_s, who.empty() ? "none" : who);
    return 1;
  }
  log::info("{} robots up: {} run of {} s", n, lockstep ? "lockstep" : "real-time",
            sc.run.duration_s);

  const double period = fleet.period_s();
  const auto lifespan_ticks = static_cast<std::uint64_t>(std::ceil(sc.torque_lifespan_s / period));
  // The wall clock of sim time 0 (resumed: as far back as the checkpoint's tick at the run's
  // pace, so that a paced run keeps its pace).
  const double pace = sc.realtime_factor > 0.0 ? sc.realtime_factor : 1.0;
  const auto wall_start =
      Clock::now() - std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(fleet.time(first_tick) / pace));
  auto last_report = wall_start;
  // Silence is counted from here, not from wall_start: a resumed simulator's wall_start lies
  // back by the checkpoint's sim time, and the agents could not answer a simulator that was
  // dead (counted from wall_start, every robot was lost at once on resuming, and one that
  // answered first was promoted over the leader).
  const auto loop_start = Clock::now();
  auto last_plan_resend = Clock::now();

  msg::WorldState world_msg;
  world_msg.robots().resize(n);
  constexpr std::size_t kMaxArrivals = 4096;  // idl/echelon.idl, WorldState.arrivals
  std::uint64_t arrivals_cut = 0;
  if (o.resume && fleet.has_channel())
    log::warn(
        "resumed with the ns-3 channel: it starts empty (the poses in flight are lost), so "
        "this run is no longer the unbroken one's");
  std::vector<double> wall_silent;  // real time: the supervisor's inputs
  std::vector<double> loop_us;      // lockstep: publishing tick k -> holding every torque of tick k
  loop_us.reserve(ticks + 1);
  for (std::uint64_t k = first_tick; k <= ticks && !dds::g_stop; ++k) {
    const double t = fleet.time(k);
    // Before anything of tick k goes out: a simulator killed from here on is resumed at k.
    if (checkpoints) checkpoints->write(fleet.checkpoint(k));
    const auto published = Clock::now();
    torques.expect(k);
    // Every plan it holds, it publishes too (transient local): they outlive the manager, and a
    // restarted manager counts its epochs on from them.
    const std::size_t added = plans::take(plan_inbox, fleet.plans(), bounds, refusals);
    for (std::size_t j = fleet.plans().size() - added; j < fleet.plans().size(); ++j) {
      msg::FormationPlan m = convert::to_msg(fleet.plans()[j]);
      plan_writer->write(&m);
    }
    // Real time: silence on the wall clock, not in sim time. A stall of the host (every process
    // off the CPU a moment) moves the simulator's clock on by as many ticks as it lasted while
    // no agent could answer; in sim time that took every robot for lost at once (5x real time:
    // 100 ms of wall clock is 0.5 s of sim time).
    if (!lockstep) torques.wall_silence(loop_start, period / sc.realtime_factor, wall_silent);
    if (const auto replanned = fleet.supervise(k, lockstep ? nullptr : &wall_silent)) {
      msg::FormationPlan m = convert::to_msg(*replanned);
      plan_writer->write(&m);
    }
    for (const auto& e : fleet.take_events()) log::fleet_event(e);
    const formation::Plan* plan = fleet.plan_at(k);
    // The plan in force once more every second (its readers drop a plan they hold): an agent
    // waits for the plan a world sample names, and once in CI, after a peer's SIGKILL, three
    // agents waited 15 s for a plan that reliable repair did not bring (docs/qos.md). This write
    // goes out from this thread, as the world samples do.
    if (plan && Clock::now() - last_plan_resend > std::chrono::seconds(1)) {
      last_plan_resend = Clock::now();
      msg::FormationPlan m = convert::to_msg(*plan);
      plan_writer->write(&m);
    }
    world_msg.tick(k);
    world_msg.t(t);
    world_msg.plan_epoch(plan ? plan->epoch : 0);
    for (std::size_t i = 0; i < n; ++i)
      world_msg.robots()[i] = convert::to_msg(robots[i].id, k, t, fleet.world().model(i),
                                              fleet.world().state(i), fleet.world().counters(i));
    // The radio channel's arrivals by this tick: each robot agent takes its own.
    world_msg.arrivals().clear();
    for (const formation::Arrival& a : fleet.arrivals()) {
      if (world_msg.arrivals().size() == kMaxArrivals) {  // the IDL's bound: the rest are lost
        if (arrivals_cut++ == 0)
          log::warn(
              "tick {}: the channel delivered more than {} poses in one tick; the rest are "
              "dropped (counted; the first is logged)",
              k, kMaxArrivals);
        continue;
      }
      world_msg.arrivals().push_back(convert::to_msg(a));
    }
    writer->write(&world_msg);
    if (lockstep) {
      const auto deadline =
          Clock::now() + std::chrono::milliseconds(static_cast<int>(o.dead_robot_timeout_s * 1000));
      if (torques.wait_complete(deadline))
        loop_us.push_back(
            std::chrono::duration<double, std::micro>(Clock::now() - published).count());
    } else {
      const auto next =
          wall_start + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>((t + period) / sc.realtime_factor));
      while (Clock::now() < next && !dds::g_stop)
        std::this_thread::sleep_until(std::min(next, Clock::now() + std::chrono::milliseconds(50)));
    }
    if (lockstep && sc.realtime_factor > 0.0)  // paced lockstep: no faster than the factor
      std::this_thread::sleep_until(
          wall_start + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>((t + period) / sc.realtime_factor)));
    if (k == ticks) break;
    for (std::size_t i = 0; i < n && fleet.has_channel(); ++i)
      if (torques.posed(i)) fleet.send(i);
    for (std::size_t i = 0; i < n; ++i) {
      const bool was_braking = fleet.driver(i).braking();
      fleet.set_torque(i, torques.command(i, lockstep, lifespan_ticks));
      if (fleet.driver(i).braking() != was_braking) {
        if (was_braking)
          log::info("robot {}: commands again at t = {:.2f} s: brake released", robots[i].id, t);
        else
          log::warn("robot {}: no command for {} s at t = {:.2f} s: its drivers brake it to a stop",
                    robots[i].id, robots[i].watchdog.timeout_s, t);
      }
    }
    fleet.step();
    if (Clock::now() - last_report > std::chrono::seconds(2)) {
      last_report = Clock::now();
      const double wall = std::chrono::duration<double>(last_report - wall_start).count();
      log::info("t = {:.1f} / {:.0f} s ({:.0f} x real time)", t, sc.run.duration_s, t / wall);
    }
  }
  // Let every reader (the recorder above all) acknowledge the last states before the writer
  // goes away; then say that this was the end (acknowledged too: it must be in before the
  // recorder sees the simulator go).
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  if (!dds::g_stop) {
    ready::say(finished_word, ready::kSimFinished);
    finished_word->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  log::info("done: {:.0f} s simulated in {:.2f} s ({:.0f} x real time)", sc.run.duration_s, wall,
            sc.run.duration_s / wall);
  for (std::size_t i = 0; i < n; ++i)
    if (const auto r = torques.refused(i))
      log::warn("robot {}: {} torque command(s) refused over the run", robots[i].id, r);
  if (const auto forged = dds::forged_samples())
    log::warn(
        "{} sample(s) speaking for another participant than their writer were dropped over the run",
        forged);
  refusals.log_totals();
  if (arrivals_cut)
    log::warn("{} channel arrival(s) beyond the world sample's bound dropped", arrivals_cut);
  if (loop_us.size() > 10) {
    std::sort(loop_us.begin(), loop_us.end());
    const auto at = [&](double q) {
      return loop_us[static_cast<std::size_t>(q * (loop_us.size() - 1))];
    };
    log::info("control loop over DDS, {} robots, {} ticks: median {:.1f} us, p99 {:.1f} us", n,
              loop_us.size(), at(0.5), at(0.99));
  }
  log::resources("simulator");
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
