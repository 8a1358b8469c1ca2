// echelon robot --id N: one robot's agent. Its role and reference robot come from the formation
// plan in force; a leader tracks the scenario's path, a follower runs its controller on its own
// state and its reference robot's. Missing or stale data brakes the robot and is reported.
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "echelon.h"
#include "echelonPubSubTypes.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"
#include "echelon/common/switch_log.hpp"

namespace echelon::service {

namespace {

// The agent's control loop, run in the middleware's listener thread: each world sample is
// answered with a torque as soon as it arrives, without handing it to another thread (that
// hand-over cost a wake-up per tick, the largest part of the loop's overhead). The simulator
// names the plan in force in every world sample; a sample that comes before arm(), or whose
// plan has not arrived yet, waits (only the newest is kept) until retry() finds its plan.
class ControlLoop : public dds::fdds::DataReaderListener {
 public:
  ControlLoop(const Options& o, const Scenario& sc, const formation::AgentSpec& spec,
              dds::Inbox<msg::FormationPlan>& plan_inbox)
      : o_(o),
        agent_(spec),
        plan_inbox_(plan_inbox),
        period_(sc.run.control_period_s),
        final_tick_(static_cast<std::int64_t>(std::llround(sc.run.duration_s / period_))) {}

  void on_data_available(dds::fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&world_, &info) == dds::ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!armed_ || !step(world_))
        if (!pending_ || world_.tick() > pending_->tick()) pending_ = world_;
    }
  }
  void on_subscription_matched(dds::fdds::DataReader*,
                               const dds::fdds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
    if (status.current_count > 0) sim_seen_ = true;
  }

  // Starts answering (with the plans in and the torque readers listening).
  void arm(dds::fdds::DataWriter* writer, std::vector<formation::Plan> plans) {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_ = writer;
    plans_ = std::move(plans);
    armed_ = true;
    if (pending_ && step(*pending_)) pending_.reset();
  }

  // Stops answering: after it returns no torque is written (the writer may go away).
  void disarm() {
    std::lock_guard<std::mutex> lock(mutex_);
    armed_ = false;
  }

  // Answers a sample that waited for its plan, if the plan has come (the main thread calls
  // this now and then).
  void retry() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (armed_ && pending_ && step(*pending_)) pending_.reset();
  }

  // Done: the last tick answered, a fatal problem, or the simulator gone (in real time its
  // last samples may have been dropped).
  bool finished() const { return done_ >= final_tick_ || failed_ || (sim_seen_ && matched_ == 0); }
  bool failed() const { return failed_; }

 private:
  // false: the sample must wait (its plan is not in yet).
  bool step(const msg::WorldState& world) {
    if (static_cast<std::int64_t>(world.tick()) <= done_ || failed_) return true;
    plans::take(plan_inbox_, plans_);
    const formation::Plan* plan = formation::plan_with_epoch(plans_, world.plan_epoch());
    if (!plan && world.plan_epoch() != 0) {
      if (!waiting_logged_)
        log::warn("robot {}: waiting for plan {} (named by the simulator at tick {})",
                  o_.robot_id, world.plan_epoch(), world.tick());
      waiting_logged_ = true;
      return false;
    }
    waiting_logged_ = false;
    const double t = world.t();
    measured_.clear();
    for (const auto& m : world.robots()) measured_[m.robot_id()] = convert::to_measurement(m);
    const auto own = measured_.find(o_.robot_id);
    if (own == measured_.end()) {
      log::error("robot {}: the simulator's world has no robot {} (another scenario?)",
                 o_.robot_id, o_.robot_id);
      failed_ = true;
      return true;
    }
    const formation::StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
      const auto it = measured_.find(id);
      return it == measured_.end() ? nullptr : &it->second;
    };
    const formation::Decision d = agent_.decide(t, period_, own->second, lookup, plan);
    if (plan) log::switch_outcome(o_.robot_id, *plan, t, d);
    msg::WheelTorque out;
    out.robot_id(o_.robot_id);
    out.tick(world.tick());
    out.tau_l(d.torque.left_nm);
    out.tau_r(d.torque.right_nm);
    out.status(static_cast<std::uint8_t>(d.status));
    out.role(static_cast<std::uint8_t>(d.role));
    out.reference_id(d.reference_id);
    out.plan_epoch(plan ? plan->epoch : 0);
    out.error(d.error_m);
    writer_->write(&out);
    if (d.status != control::CommandStatus::kOk && braking_++ % 250 == 0)
      log::warn("robot {}: {} at t = {:.2f} s", o_.robot_id, control::to_string(d.status), t);
    done_ = static_cast<std::int64_t>(world.tick());
    return true;
  }

  const Options& o_;
  formation::RobotAgent agent_;
  dds::Inbox<msg::FormationPlan>& plan_inbox_;
  const double period_;
  const std::int64_t final_tick_;
  std::mutex mutex_;  // one sample at a time, and arm() against the listener
  bool armed_ = false;
  dds::fdds::DataWriter* writer_ = nullptr;
  std::vector<formation::Plan> plans_;
  bool waiting_logged_ = false;
  msg::WorldState world_;
  std::optional<msg::WorldState> pending_;
  std::map<std::uint32_t, control::RobotMeasurement> measured_;
  std::uint64_t braking_ = 0;
  std::atomic<std::int64_t> done_{-1};
  std::atomic<bool> failed_{false};
  std::atomic<int> matched_{0};
  std::atomic<bool> sim_seen_{false};
};

}  // namespace

int run_robot(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  const formation::AgentSpec* spec = nullptr;
  std::string ids;
  for (const auto& a : sc.run.agents) {
    ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
    if (a.id == o.robot_id) spec = &a;
  }
  if (!spec)
    throw InputError("robot " + std::to_string(o.robot_id) + " is not in " + o.scenario +
                     " (robots: " + ids + ")");
  const bool lockstep = sc.mode == TimingMode::kLockstep;

  // Listeners outlive the participant: they may run until it is deleted.
  dds::Inbox<msg::FormationPlan> plan_inbox;
  ControlLoop loop(o, sc, *spec, plan_inbox);
  dds::Participant p(o.domain, dds::profiles_file(o.qos),
                     "echelon.robot." + std::to_string(o.robot_id));
  const auto topics = dds::make_topics(p);
  auto* world_reader =
      p.reader(topics.world, lockstep ? "echelon.world.lockstep" : "echelon.world.realtime", &loop);
  p.reader(topics.plan, "echelon.plan", &plan_inbox);
  auto* writer = p.writer(topics.torque, "echelon.torque");

  std::vector<formation::Plan> plans;
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000));
  // Torques are volatile: the simulator and the recorder must listen before the first one.
  if (!dds::Participant::wait_for_readers(writer, o.torque_readers, timeout)) {
    log::error("robot {}: {} torque readers (simulator, recorder) did not appear within {} s",
               o.robot_id, o.torque_readers, o.startup_timeout_s);
    return 1;
  }
  if (!plans::wait_for(plan_inbox, plans, sc.run.plans.size(), timeout)) {
    log::error("robot {}: the formation plans did not arrive within {} s (is the manager up?)",
               o.robot_id, o.startup_timeout_s);
    return 1;
  }
  if (!ready::wait_for_writers(world_reader, 1, timeout)) {
    log::error("robot {}: the simulator's world writer did not appear within {} s", o.robot_id,
               o.startup_timeout_s);
    return 1;
  }
  loop.arm(writer, std::move(plans));
  ready::announce(p, topics, "echelon.robot." + std::to_string(o.robot_id));
  while (!dds::g_stop && !loop.finished()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    loop.retry();
  }
  loop.disarm();
  if (loop.failed()) return 1;
  // Let the last torques be acknowledged before the writer goes away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  log::info("robot {}: peak resident memory {:.1f} MB", o.robot_id, usage.ru_maxrss / 1024.0);
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
