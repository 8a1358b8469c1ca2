// echelon robot --id N: one robot's agent. Its role and reference robot come from the formation
// plan in force; a leader tracks the scenario's path, a follower runs its controller on its own
// state and its reference robot's. Missing or stale data brakes the robot and is reported.

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <system_error>
#include <thread>

#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/impaired_transport.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/link_stats.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"
#include "echelon/common/switch_log.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::service {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The agent's control loop, run in the middleware's listener threads: each world sample is
// answered with a pose and a torque as soon as it can be, without handing it to another thread
// (that hand-over cost a wake-up per tick, the largest part of the loop's overhead). The
// robot reads only its own state from the world (on-board sensing); the others come from the
// robot-to-robot pose topic, through the link model. The simulator names the plan in force in
// every world sample; a sample that comes before arm(), whose plan has not arrived yet, or (in
// lockstep) for which the link model says a peer's pose has arrived that has not come over
// DDS yet, waits (only the newest is kept) until a pose, the plan or retry() lets it go.
class ControlLoop : public dds::fdds::DataReaderListener {
 public:
  ControlLoop(const Options& o, const Scenario& sc, const formation::AgentSpec& spec,
              dds::Inbox<msg::FormationPlan>& plan_inbox)
      : o_(o),
        agent_(spec),
        view_(spec.id, ids_of(sc), read_model(sc), sc.run.control_period_s),
        plan_inbox_(plan_inbox),
        lockstep_(sc.mode == TimingMode::kLockstep),
        period_(sc.run.control_period_s),
        bounds_(inbound::Bounds::of(sc)),
        refusals_("robot " + std::to_string(o.robot_id)),
        final_tick_(static_cast<std::int64_t>(sc.run.final_tick())) {
    for (const auto& s : sc.run.silent)
      if (s.robot == o.robot_id) silent_.push_back(s);
  }

  void on_data_available(dds::fdds::DataReader* reader) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&world_, &info) == dds::ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (const auto problem = inbound::check(world_, bounds_)) {
        refusals_.add("echelon/world", "tick " + std::to_string(world_.tick()) + ": " + *problem);
        continue;
      }
      if (!pending_) pending_since_ = Clock::now();  // since when this robot waits
      if (!pending_ || world_.tick() > pending_->tick()) pending_ = world_;
    }
    try_pending();
  }
  void on_subscription_matched(dds::fdds::DataReader*,
                               const dds::fdds::SubscriptionMatchedStatus& status) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    matched_ = status.current_count;
    if (status.current_count > 0) sim_seen_ = true;
    if (status.current_count > 0) gone_logged_ = false;  // back: a later loss is news again
    if (status.current_count == 0) sim_gone_since_ = Clock::now();
  }

  // The robot-to-robot poses (a second listener on the same loop).
  class Poses : public dds::fdds::DataReaderListener {
   public:
    explicit Poses(ControlLoop& loop) : loop_(loop) {}
    void on_data_available(dds::fdds::DataReader* reader) override {
      msg::RobotPose m;
      dds::fdds::SampleInfo info;
      // Local: the listener may run on several receive threads at once.
      std::vector<std::pair<dds::fdds::InstanceHandle_t, formation::PoseSample>> got;
      std::vector<std::pair<std::uint64_t, double>> stamps;  // seq, latency (ms)
      std::vector<dds::GuidPrefix> prefixes;                 // the writers' participants
      const std::int64_t now = wall_ns();
      while (reader->take_next_sample(&m, &info) == dds::ReturnCode::RETCODE_OK)
        if (info.valid_data && m.robot_id() != loop_.o_.robot_id &&
            dds::admitted(m, info.publication_handle)) {
          if (const auto problem = inbound::check(m, loop_.bounds_)) {
            loop_.refusals_.add("echelon/robot_pose",
                                "from robot " + std::to_string(m.robot_id()) + ": " + *problem);
            continue;
          }
          got.emplace_back(info.publication_handle, convert::from_msg(m));
          stamps.emplace_back(m.seq(), inbound::latency_ms(now, m.sent_ns()));
          dds::GuidPrefix prefix;
          std::memcpy(prefix.data(), info.sample_identity.writer_guid().guidPrefix.value,
                      prefix.size());
          prefixes.push_back(prefix);
        }
      // Its own samples come back to it (it reads the topic it writes): nothing to do for
      // those. (Were intraprocess delivery on, they would come inside its own write, under the
      // loop's lock: hence the recursive lock and in_step_.)
      if (got.empty()) return;
      std::lock_guard<std::recursive_mutex> lock(loop_.mutex_);
      for (std::size_t i = 0; i < got.size(); ++i) {
        const auto& [handle, pose] = got[i];
        if (loop_.publisher_of_.emplace(handle, pose.robot).second && loop_.wire_) {
          // A new peer: its participant's datagrams are impaired from now on.
          dds::GuidPrefix prefix;
          std::memcpy(prefix.data(), prefixes[i].data(), prefix.size());
          loop_.wire_->learn(prefix, pose.robot);
        }
        loop_.view_.receive(pose);
        loop_.stats_[pose.robot].add(stamps[i].first, stamps[i].second);
      }
      if (!loop_.in_step_) loop_.try_pending();
    }
    void on_subscription_matched(dds::fdds::DataReader*,
                                 const dds::fdds::SubscriptionMatchedStatus& status) override {
      if (status.current_count_change >= 0) return;
      std::lock_guard<std::recursive_mutex> lock(loop_.mutex_);
      // A peer's process has gone: the link model's samples of it will not come.
      const auto it = loop_.publisher_of_.find(status.last_publication_handle);
      if (it != loop_.publisher_of_.end()) loop_.view_.set_gone(it->second, true);
      if (!loop_.in_step_) loop_.try_pending();
    }

   private:
    ControlLoop& loop_;
  };

  // Starts answering (with the plans in and the torque readers listening).
  void arm(dds::fdds::DataWriter* torque_writer, dds::fdds::DataWriter* pose_writer,
           std::vector<formation::Plan> plans) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    torque_writer_ = torque_writer;
    pose_writer_ = pose_writer;
    plans_ = std::move(plans);
    armed_ = true;
    try_pending();
  }

  // Stops answering: after it returns nothing is written (the writers may go away).
  void disarm() {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    armed_ = false;
  }

  // Answers a sample that waited for its plan, if the plan has come; gives up on peers whose
  // poses have not come within the dead-robot timeout (the main thread calls this now and then).
  void retry() {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (pending_ && armed_ && Clock::now() - pending_since_ > dead_after()) {
      for (const auto& [peer, tick] : view_.missing(pending_->tick(), needed(*pending_))) {
        log::warn("robot {}: no pose of robot {} (tick {}) within {} s: taken as gone", o_.robot_id,
                  peer, tick, o_.dead_robot_timeout_s / 2);
        view_.set_gone(peer, true);
      }
    }
    try_pending();
  }

  // The transport's impairment (network.model: transport): the loop tells it who its peers are.
  void set_wire(std::shared_ptr<dds::WireImpairment> wire) { wire_ = std::move(wire); }

  // echelon net set: new delay, jitter, loss and duplication for the links from `from` (every
  // peer when negative) into this robot; bursts give way to the Bernoulli loss, noise stays.
  // Returns what was done, or why not (ok false).
  std::string set_links(const Scenario& sc, const msg::NetRequest& r, bool& ok) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    ok = false;
    if (lockstep_)
      return "a lockstep run's network is the scenario's (it must repeat exactly): real-time runs "
             "only";
    if (sc.run.network.radio)
      return "the links are the ns-3 channel's (network.model: ns3): it decides every delay and "
             "loss";
    for (double v : {r.delay_ms(), r.jitter_ms(), r.loss(), r.duplicate()})
      if (!std::isfinite(v) || v < 0.0)
        return "delay, jitter, loss and duplication must be finite and >= 0";
    if (r.loss() > 1.0 || r.duplicate() > 1.0)
      return "loss and duplication are probabilities: at most 1";
    std::vector<std::uint32_t> peers;
    for (const auto& rb : sc.run.robots)
      if (rb.id != o_.robot_id &&
          (r.from_id() < 0 || rb.id == static_cast<std::uint32_t>(r.from_id())))
        peers.push_back(rb.id);
    if (peers.empty())
      return r.from_id() == static_cast<long>(o_.robot_id)
                 ? "a robot has no link from itself"
                 : "no robot " + std::to_string(r.from_id()) + " in this run";
    for (std::uint32_t peer : peers) {
      formation::LinkImpairment im = configured(sc, peer);
      im.delay_ms = r.delay_ms();
      im.jitter_ms = r.jitter_ms();
      im.loss = r.loss();
      im.duplicate = r.duplicate();
      im.burst.reset();
      if (wire_)
        wire_->set(peer, im);
      else
        view_.set_link(peer, im);
    }
    ok = true;
    char what[160];
    std::snprintf(
        what, sizeof what,
        "%zu link(s) into robot %u now %.1f ms +- %.1f ms, loss %.3f, duplicate %.3f (%s model)",
        peers.size(), o_.robot_id, r.delay_ms(), r.jitter_ms(), r.loss(), r.duplicate(),
        sc.network_model.c_str());
    return what;
  }

  // What this robot measures of each link into it (echelon/link_status; and the log at the end).
  std::vector<msg::LinkStatus> link_status(const Scenario& sc) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    std::vector<msg::LinkStatus> out;
    for (const auto& r : sc.run.robots) {
      if (r.id == o_.robot_id) continue;
      const formation::LinkImpairment im = configured(sc, r.id);
      const links::LinkStats& st = stats_[r.id];
      const auto& c = view_.counters(r.id);
      msg::LinkStatus m;
      m.from_id(r.id);
      m.to_id(o_.robot_id);
      m.model(sc.network_model);
      m.configured_delay_ms(im.delay_ms);
      m.configured_jitter_ms(im.jitter_ms);
      m.configured_loss(im.burst ? std::nan("") : im.loss);
      m.received(st.received());
      m.expected(st.expected());
      m.loss(st.loss());
      m.median_latency_ms(st.latency_ms(0.5));
      m.p99_latency_ms(st.latency_ms(0.99));
      m.read_loss(c.decided ? static_cast<double>(c.lost) / c.decided : 0.0);
      out.push_back(m);
    }
    return out;
  }

  // Done: the last tick answered, a fatal problem, or the simulator gone: at the end (in real
  // time its last samples may have been dropped: within a second of it), or mid-run and not
  // back within --sim-grace (a restarted simulator resumes: checkpoint.hpp).
  bool finished() {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (done_ >= final_tick_ || failed_) return true;
    if (!sim_seen_ || matched_ > 0) return false;
    const std::int64_t slack =
        lockstep_ ? 0 : static_cast<std::int64_t>(std::llround(1.0 / period_));
    if (done_ + slack >= final_tick_) return true;
    if (!gone_logged_)
      log::warn(
          "robot {}: the simulator went away at tick {}: waiting up to {} s for it to come back",
          o_.robot_id, done_.load(), o_.sim_grace_s);
    gone_logged_ = true;
    if (Clock::now() - sim_gone_since_ < std::chrono::duration<double>(o_.sim_grace_s))
      return false;
    log::error("robot {}: the simulator did not come back within {} s", o_.robot_id,
               o_.sim_grace_s);
    return true;
  }
  bool failed() const { return failed_; }
  const inbound::Bounds& bounds() const { return bounds_; }
  inbound::Refusals& refusals() { return refusals_; }

 private:
  // The impairment in force on the link from `peer` (the scenario's, or what net set made it).
  formation::LinkImpairment configured(const Scenario& sc, std::uint32_t peer) const {
    if (wire_) return wire_->between(peer);
    const formation::LinkImpairment* l = view_.link(peer);
    return l ? *l : sc.run.network.between(peer, o_.robot_id);
  }
  // What the link model applies where this robot reads: everything with the sim model; with
  // the transport model the wire has delayed and dropped already, and only the noise is left.
  static formation::NetworkSpec read_model(const Scenario& sc) {
    formation::NetworkSpec net = sc.run.network;
    if (sc.network_model == "transport")
      for (auto& l : net.links) {
        formation::LinkImpairment noise_only;
        noise_only.noise = l.impairment.noise;
        l.impairment = noise_only;
      }
    return net;
  }
  static std::vector<std::uint32_t> ids_of(const Scenario& sc) {
    std::vector<std::uint32_t> ids;
    for (const auto& r : sc.run.robots) ids.push_back(r.id);
    return ids;
  }
  // A peer's pose is waited for half the dead-robot timeout: this robot must answer the
  // simulator before the simulator, waiting as long, takes it for dead too.
  std::chrono::milliseconds dead_after() const {
    return std::chrono::milliseconds(static_cast<int>(o_.dead_robot_timeout_s * 500));
  }
  std::vector<std::uint32_t> needed(const msg::WorldState& world) {
    return agent_.listens_to(formation::plan_with_epoch(plans_, world.plan_epoch()));
  }
  void try_pending() {
    if (armed_ && pending_ && step(*pending_)) pending_.reset();
  }

  // false: the sample must wait (its plan or a peer's pose is not in yet).
  bool step(const msg::WorldState& world) {
    // A restarted simulator publishes again the tick it was killed in (its checkpoint's): this
    // robot may have answered it already, to the dead one. The same answer again (it is what
    // the decision was; deciding twice would step the controllers twice).
    if (static_cast<std::int64_t>(world.tick()) == done_ && answered_ && !failed_) {
      if (!resent_logged_)
        log::warn("robot {}: tick {} again (a restarted simulator): the same answer", o_.robot_id,
                  world.tick());
      resent_logged_ = true;
      if (!last_silent_) pose_writer_->write(&last_pose_);
      torque_writer_->write(&last_torque_);
      return true;
    }
    if (static_cast<std::int64_t>(world.tick()) <= done_ || failed_) return true;
    resent_logged_ = false;
    plans::take(plan_inbox_, plans_, bounds_, refusals_);
    const formation::Plan* plan = formation::plan_with_epoch(plans_, world.plan_epoch());
    if (!plan && world.plan_epoch() != 0) {
      if (!waiting_logged_)
        log::warn("robot {}: waiting for plan {} (named by the simulator at tick {})", o_.robot_id,
                  world.plan_epoch(), world.tick());
      waiting_logged_ = true;
      return false;
    }
    waiting_logged_ = false;
    // The radio channel's word on which peers' samples have reached this robot by this tick.
    // (A sample is read at the earliest at the tick after it was sent: one that claims later
    // is not the channel's.)
    for (const auto& a : world.arrivals())
      if (a.to_id() == o_.robot_id && a.tick() < world.tick())
        view_.deliver(a.from_id(), a.tick(), world.tick());
    // Lockstep: what the link model says has arrived by this tick must be here first.
    if (lockstep_ && !view_.missing(world.tick(), agent_.listens_to(plan)).empty()) return false;
    const msg::RobotState* own = nullptr;
    for (const auto& m : world.robots())
      if (m.robot_id() == o_.robot_id) own = &m;
    if (!own) {
      log::error("robot {}: the simulator's world has no robot {} (another scenario?)", o_.robot_id,
                 o_.robot_id);
      failed_ = true;
      return true;
    }
    const double t = world.t();
    // faults.silent: a hung agent, for fault experiments over DDS too. It sends its peers
    // nothing and the simulator no command: only a torque sample marked "no command" (status
    // 255), so that a lockstep simulator need not wait out its --dead-after and the run stays
    // the same as in process.
    for (const auto& s : silent_)
      if (s.at(t)) {
        if (!silent_logged_)
          log::warn("robot {}: silent from t = {:.2f} s (faults.silent)", o_.robot_id, t);
        silent_logged_ = true;
        msg::WheelTorque none;
        none.robot_id(o_.robot_id);
        none.tick(world.tick());
        none.status(experiment::kNoCommandStatus);
        none.role(static_cast<std::uint8_t>(formation::Role::kUnassigned));
        torque_writer_->write(&none);
        last_torque_ = none;
        last_silent_ = true;  // its peers get nothing, again
        answered_ = true;
        done_ = static_cast<std::int64_t>(world.tick());
        return true;
      }
    silent_logged_ = false;
    in_step_ = true;
    view_.advance(world.tick());
    const formation::Decision d =
        agent_.decide(world.tick(), t, period_, convert::to_measurement(*own), view_, plan);
    if (plan) log::switch_outcome(o_.robot_id, *plan, t, d);
    // The pose first: the others may wait for it at the next tick.
    msg::RobotPose pose = convert::to_msg(d.pose, t, wall_ns());
    pose.seq(seq_++);
    pose_writer_->write(&pose);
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
    out.safety(static_cast<std::uint8_t>(d.safety));
    out.safety_change(d.safety_change_nm);
    torque_writer_->write(&out);
    last_pose_ = pose;
    last_torque_ = out;
    last_silent_ = false;
    answered_ = true;
    if (d.safety != formation::Safety::kPassed) {
      ++safety_changed_;
      safety_braked_ += d.safety == formation::Safety::kBraking;
      safety_largest_nm_ = std::max(safety_largest_nm_, d.safety_change_nm);
    }
    if (d.status != control::CommandStatus::kOk && braking_++ % 250 == 0)
      log::warn("robot {}: {} at t = {:.2f} s", o_.robot_id, control::to_string(d.status), t);
    done_ = static_cast<std::int64_t>(world.tick());
    in_step_ = false;
    return true;
  }

  const Options& o_;
  formation::RobotAgent agent_;
  formation::PeerView view_;
  std::map<dds::fdds::InstanceHandle_t, std::uint32_t> publisher_of_;
  std::map<std::uint32_t, links::LinkStats> stats_;  // per peer: the link into this robot
  std::shared_ptr<dds::WireImpairment> wire_;        // network.model: transport
  std::uint64_t seq_ = 0;
  dds::Inbox<msg::FormationPlan>& plan_inbox_;
  const bool lockstep_;
  const double period_;
  const inbound::Bounds bounds_;
  inbound::Refusals refusals_;  // samples dropped (inbound.hpp)
  const std::int64_t final_tick_;
  std::vector<experiment::SilentAgent> silent_;  // faults.silent: spans it sends nothing
  bool silent_logged_ = false;
  // One sample at a time, and arm() against the listeners. Recursive: a sample from a peer can
  // come in the same call as its own, delivered inside its own write (in_step_).
  std::recursive_mutex mutex_;
  bool in_step_ = false;
  bool armed_ = false;
  dds::fdds::DataWriter* torque_writer_ = nullptr;
  dds::fdds::DataWriter* pose_writer_ = nullptr;
  std::vector<formation::Plan> plans_;
  bool waiting_logged_ = false;
  msg::WorldState world_;
  std::optional<msg::WorldState> pending_;
  Clock::time_point pending_since_{};
  std::uint64_t braking_ = 0;
  std::uint64_t safety_changed_ = 0, safety_braked_ = 0;
  double safety_largest_nm_ = 0.0;

 public:
  void log_safety() const {
    if (safety_changed_ > 0)
      log::info(
          "robot {}: the safety filter changed {} commands (the largest change {:.2f} N m); "
          "{} of them braking, no torque pair being safe",
          o_.robot_id, safety_changed_, safety_largest_nm_, safety_braked_);
  }

 private:
  std::atomic<std::int64_t> done_{-1};
  std::atomic<bool> failed_{false};
  std::atomic<int> matched_{0};
  std::atomic<bool> sim_seen_{false};
  Clock::time_point sim_gone_since_{};
  bool gone_logged_ = false;
  // The last tick's answer, sent again to a restarted simulator.
  msg::RobotPose last_pose_;
  msg::WheelTorque last_torque_;
  bool answered_ = false;
  bool last_silent_ = false;
  bool resent_logged_ = false;
};

// The scenario's agent of robot `id`; throws InputError naming the robots there are.
const formation::AgentSpec& agent_of(const Scenario& sc, const std::string& file,
                                     std::uint32_t id) {
  std::string ids;
  for (const auto& a : sc.run.agents) {
    if (a.id == id) return a;
    ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
  }
  throw InputError("robot " + std::to_string(id) + " is not in " + file + " (robots: " + ids + ")");
}

// One robot's agent, with the scenario loaded (once per process: the agents of `echelon robots`
// share it, read only).
int run_agent(const Options& o, const Scenario& sc) {
  const formation::AgentSpec& spec = agent_of(sc, o.scenario, o.robot_id);
  const bool lockstep = sc.mode == TimingMode::kLockstep;

  // Listeners outlive the participant: they may run until it is deleted.
  dds::Inbox<msg::FormationPlan> plan_inbox;
  ControlLoop loop(o, sc, spec, plan_inbox);
  ControlLoop::Poses poses(loop);
  dds::Inbox<msg::NetRequest> net_requests;
  std::shared_ptr<dds::WireImpairment> wire;
  if (sc.network_model == "transport") {
    wire = std::make_shared<dds::WireImpairment>(o.robot_id, sc.run.network);
    loop.set_wire(wire);
  }
  // Restarted: ports of its own, not the dead agent's (dds.hpp).
  dds::Participant p(o.domain, dds::profiles_file(o.qos),
                     "echelon.robot." + std::to_string(o.robot_id), wire,
                     o.resume ? dds::late_participant_id(o.agent_index) : -1);
  const auto topics = dds::make_topics(p);
  // What it says of itself goes in its own partition: the permissions grant that one alone
  // (docs/security.md); everyone reads every robot's.
  const std::string own = dds::robot_partition(o.robot_id);
  const dds::Mode mode = lockstep ? dds::Mode::kLockstep : dds::Mode::kRealtime;
  auto* world_reader = p.reader(topics.world, dds::profile(dds::kWorld, mode), &loop);
  p.reader(topics.plan, dds::profile(dds::kPlan), &plan_inbox);
  auto* writer = p.writer(topics.torque, dds::profile(dds::kTorque, mode), nullptr, own);
  const char* pose_profile = dds::profile(dds::kPose, mode);
  auto* pose_writer = p.writer(topics.pose, pose_profile, nullptr, own);
  auto* pose_reader = p.reader(topics.pose, pose_profile, &poses, dds::kAllRobotsPartition);
  const int peers = static_cast<int>(sc.run.robots.size()) - 1;

  std::vector<formation::Plan> plans;
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000));
  // Torques are volatile: the simulator and the recorder must listen before the first one.
  if (!dds::Participant::wait_for_readers(writer, o.torque_readers, timeout)) {
    log::error("robot {}: {} torque readers (simulator, recorder) did not appear within {} s",
               o.robot_id, o.torque_readers, o.startup_timeout_s);
    return 1;
  }
  if (!plans::wait_for(plan_inbox, plans, sc.run.plans.size(), timeout, loop.bounds(),
                       loop.refusals())) {
    log::error("robot {}: the formation plans did not arrive within {} s (is the manager up?)",
               o.robot_id, o.startup_timeout_s);
    return 1;
  }
  if (!ready::wait_for_writers(world_reader, 1, timeout)) {
    log::error("robot {}: the simulator's world writer did not appear within {} s", o.robot_id,
               o.startup_timeout_s);
    return 1;
  }
  // Poses are volatile too: every peer must hear ours, and we theirs, before tick 0 (a robot
  // that starts late is waited for by nobody: it goes on without the ones that are missing).
  // Its own reader and writer match each other as well: peers + 1 (counting `peers` let one
  // peer be missing, and in CI a robot lost a peer's first two poses that way). A restarted
  // robot does not wait long: a peer may be dead.
  const auto match_timeout =
      o.resume ? std::min(timeout, std::chrono::milliseconds(2000)) : timeout;
  const bool late = !dds::Participant::wait_for_readers(pose_writer, peers + 1, match_timeout) ||
                    !ready::wait_for_writers(pose_reader, peers + 1, match_timeout);
  if (late && !dds::g_stop)
    log::warn("robot {}: not every peer's pose reader and writer matched within {} s", o.robot_id,
              o.startup_timeout_s);
  auto* link_writer = p.writer(topics.links, dds::profile(dds::kLinks), nullptr, own);
  auto* net_answers = p.writer(topics.net_status, dds::profile(dds::kNetStatus), nullptr, own);
  p.reader(topics.net_request, dds::profile(dds::kNetRequest), &net_requests);
  std::vector<dds::Inbox<msg::NetRequest>::Item> net_items;
  auto serve_net = [&] {
    net_requests.drain(net_items, std::chrono::microseconds(0));
    for (const auto& it : net_items) {
      const msg::NetRequest& r = it.data;
      if (r.to_id() >= 0 && r.to_id() != static_cast<long>(o.robot_id)) continue;
      bool ok = false;
      msg::NetStatus s;
      s.request_id(r.request_id());
      s.client(r.client());
      s.robot_id(o.robot_id);
      s.reason(loop.set_links(sc, r, ok).substr(0, 250));
      s.accepted(ok);
      net_answers->write(&s);
      if (ok)
        log::info("robot {}: net set from {}: {}", o.robot_id, r.client().to_string(),
                  s.reason().to_string());
      else
        log::warn("robot {}: net set from {} refused: {}", o.robot_id, r.client().to_string(),
                  s.reason().to_string());
    }
    net_items.clear();
  };
  loop.arm(writer, pose_writer, std::move(plans));
  ready::announce(p, topics, "echelon.robot." + std::to_string(o.robot_id));
  auto publish_links = [&] {
    for (auto& m : loop.link_status(sc)) link_writer->write(&m);
  };
  auto last_links = std::chrono::steady_clock::now();
  while (!dds::g_stop && !loop.finished()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    loop.retry();
    serve_net();
    if (std::chrono::steady_clock::now() - last_links > std::chrono::seconds(1)) {
      last_links = std::chrono::steady_clock::now();
      publish_links();
    }
  }
  loop.disarm();
  publish_links();
  for (const auto& m : loop.link_status(sc))
    if (m.received() > 0)
      log::info(
          "robot {}: link {} -> {}: {} of {} samples ({:.1f} % lost), latency median {:.2f} ms, "
          "p99 {:.2f} ms",
          o.robot_id, m.from_id(), m.to_id(), m.received(), m.expected(), 100.0 * m.loss(),
          m.median_latency_ms(), m.p99_latency_ms());
  loop.refusals().log_totals();
  loop.log_safety();
  if (loop.failed()) return 1;
  // Let the last torques and poses be acknowledged before the writers go away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  pose_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  return dds::g_stop ? 130 : 0;
}

}  // namespace

int run_robot(const Options& o) { return run_agent(o, load_scenario(o.scenario)); }

std::vector<std::uint32_t> parse_ids(const std::string& list) {
  std::vector<std::uint32_t> ids;
  std::set<std::uint32_t> seen;
  const auto number = [&](const std::string& text) {
    std::uint32_t v = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || error != std::errc() || end != text.data() + text.size())
      throw InputError("--ids " + list + ": '" + text + "' is not a robot id");
    return v;
  };
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string item = list.substr(at, comma - at);
    const std::size_t dash = item.find('-');
    const std::uint32_t first = number(item.substr(0, dash));
    const std::uint32_t last = dash == std::string::npos ? first : number(item.substr(dash + 1));
    if (last < first) throw InputError("--ids " + list + ": " + item + " is a reversed range");
    // (Checked before anything is made of it: 0-4294967295 would be billions of agents.)
    if (ids.size() + (last - first) >= kMaxAgentsPerProcess)
      throw InputError("--ids " + list + ": more than " + std::to_string(kMaxAgentsPerProcess) +
                       " robots for one process");
    for (std::uint64_t id = first; id <= last; ++id) {
      if (!seen.insert(static_cast<std::uint32_t>(id)).second)
        throw InputError("--ids " + list + ": robot " + std::to_string(id) + " is named twice");
      ids.push_back(static_cast<std::uint32_t>(id));
    }
    at = comma + 1;
  }
  return ids;
}

int run_robots(const Options& o, const std::vector<std::uint32_t>& ids) {
  // Every id is checked before any agent starts: a bad one is the command's error, not one
  // thread's.
  const Scenario sc = load_scenario(o.scenario);
  for (const auto id : ids) agent_of(sc, o.scenario, id);
  // An agent that fails (not stopped) stops the others of its process: the launcher then starts
  // the process again whole, as it would a process of one robot (the others resume).
  std::atomic<int> failed{0};
  std::vector<std::thread> agents;
  agents.reserve(ids.size());
  const auto agent = [&](std::size_t i) {
    Options one = o;
    one.robot_id = ids[i];
    one.agent_index = static_cast<int>(i);
    int status = 1;
    try {
      status = run_agent(one, sc);
    } catch (const std::exception& e) {
      log::error("robot {}: {}", ids[i], e.what());
    }
    int none = 0;
    if (status != 0 && status != 130 && failed.compare_exchange_strong(none, status)) {
      log::error("robot {} failed (status {}): stopping the other agents of its process", ids[i],
                 status);
      dds::g_stop = true;
    }
  };
  try {
    for (std::size_t i = 0; i < ids.size(); ++i) agents.emplace_back(agent, i);
  } catch (const std::system_error& e) {  // no thread to be had: stop the ones started
    log::error("robots {}: cannot start an agent's thread: {}", ids.front(), e.what());
    failed = 1;
    dds::g_stop = true;
  }
  for (auto& a : agents) a.join();
  if (failed) return failed;
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
