// echelon record: subscribes to states, torques and plans and writes the trajectory CSV (state
// at tick k, torque commanded at tick k, desired pose, error) and the metrics JSON.
#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"
#include "echelonPubSubTypes.h"
#include "mcap_recording.hpp"

namespace echelon::service {

int run_record(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  const bool lockstep = sc.mode == TimingMode::kLockstep;
  // Every inbox outlives the participant: its listeners may run until it is deleted (an inbox
  // declared after it was destroyed first, and a late unmatch wrote into a dead stack frame).
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::WheelTorque> torques;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  dds::Inbox<msg::LinkStatus> link_inbox;
  dds::Inbox<msg::ServiceReady> word_inbox;
  // With --mcap, what else travels on the bus (requests and answers, the robots' poses).
  dds::Inbox<msg::RobotPose> pose_inbox;
  dds::Inbox<msg::FormationRequest> request_inbox;
  dds::Inbox<msg::FormationStatus> status_inbox;
  dds::Inbox<msg::NetRequest> net_request_inbox;
  dds::Inbox<msg::NetStatus> net_status_inbox;
  // Resumed: ports of its own, not the dead recorder's (dds.hpp).
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.recorder", nullptr,
                     o.resume ? dds::late_participant_id() : -1);
  const auto topics = dds::make_topics(p);
  const dds::Mode mode = lockstep ? dds::Mode::kLockstep : dds::Mode::kRealtime;
  auto* world_reader = p.reader(topics.world, dds::profile(dds::kWorld, mode), &states);
  p.reader(topics.torque, dds::profile(dds::kTorque, mode), &torques, dds::kAllRobotsPartition);
  p.reader(topics.plan, dds::profile(dds::kPlan), &plan_inbox);
  p.reader(topics.links, dds::profile(dds::kLinks), &link_inbox, dds::kAllRobotsPartition);
  // The simulator's word that it ran to the end (ready.hpp).
  p.reader(topics.ready, dds::profile(dds::kReady), &word_inbox, dds::kEveryPartition);
  std::unique_ptr<McapRecording> mcap;
  if (o.mcap) {
    p.reader(topics.pose, dds::profile(dds::kPose, mode), &pose_inbox, dds::kAllRobotsPartition);
    p.reader(topics.request, dds::profile(dds::kRequest), &request_inbox);
    p.reader(topics.status, dds::profile(dds::kStatus), &status_inbox);
    p.reader(topics.net_request, dds::profile(dds::kNetRequest), &net_request_inbox);
    p.reader(topics.net_status, dds::profile(dds::kNetStatus), &net_status_inbox,
             dds::kAllRobotsPartition);
    const auto path = std::filesystem::path(o.out) / "run.mcap";
    std::filesystem::create_directories(o.out);
    if (o.resume && std::filesystem::exists(path)) {
      // The recording of the recorder that died: made whole, then kept beside the new one.
      auto kept = path;
      for (int i = 1; std::filesystem::exists(kept); ++i)
        kept = std::filesystem::path(o.out) / ("run." + std::to_string(i) + ".mcap");
      try {
        const auto r = mcap::recover(path.string());
        std::filesystem::rename(path, kept);
        log::warn(
            "recorder: {} recovered: {} messages in {} chunks kept, {} torn bytes dropped; "
            "the rest of the run goes to {}",
            kept.string(), r.messages, r.chunks, r.dropped_bytes, path.string());
      } catch (const InputError& e) {
        // What cannot be mended is kept as it is, beside the new recording: the run goes on.
        kept.replace_extension(".unrecovered");
        std::filesystem::rename(path, kept);
        log::error("recorder: {} (kept as {}); the rest of the run goes to {}", e.what(),
                   kept.string(), path.string());
      }
    }
    mcap = std::make_unique<McapRecording>(path.string(), sc,
                                           lockstep ? "dds-lockstep" : "dds-realtime");
  }
  const inbound::Bounds bounds = inbound::Bounds::of(sc);
  inbound::Refusals refusals("recorder");
  std::map<std::pair<std::uint32_t, std::uint32_t>, results::LinkReport> links;  // newest per link
  // The sim time the recording has reached (what messages of no tick are stamped with).
  double written_t = 0;
  std::vector<dds::Inbox<msg::LinkStatus>::Item> l_items;
  const auto take_links = [&] {
    link_inbox.drain(l_items, std::chrono::microseconds(0));
    for (const auto& it : l_items)
      if (const auto problem = inbound::check(it.data, bounds))
        refusals.add("echelon/link_status", *problem);
      else {
        links[{it.data.from_id(), it.data.to_id()}] = convert::from_msg(it.data);
        if (mcap) mcap->link(it.data, written_t);
      }
    l_items.clear();
  };

  const auto& robots = sc.run.robots;
  const std::size_t n = robots.size();
  const double period = sc.run.control_period_s;
  const std::uint64_t final_tick = sc.run.final_tick();
  std::vector<formation::Plan> plans;
  std::map<std::uint64_t, std::map<std::uint32_t, msg::RobotState>> state_at;
  std::map<std::uint64_t, std::uint32_t> epoch_at;  // the plan in force, as the simulator says
  std::map<std::uint64_t, std::map<std::uint32_t, msg::WheelTorque>> torque_at;
  // For the MCAP file: a tick's world sample and poses, the plans written so far, a tick's rows.
  std::map<std::uint64_t, msg::WorldState> world_at;
  std::map<std::uint64_t, std::map<std::uint32_t, msg::RobotPose>> pose_at;
  std::size_t plans_written = 0;
  std::vector<experiment::TrajectoryRow> tick_rows;
  // Written as it goes (a killed recorder leaves every tick it had flushed); a restarted one
  // resumes the file.
  std::filesystem::create_directories(o.out);
  // The metrics are tallied as rows are written: a long run's rows are not kept in memory.
  experiment::RunTally tally = results::tally_for(sc);
  if (o.resume) tally.set_channel_partial();  // the arrivals before the restart are gone
  results::TrajectoryAppender trajectory((std::filesystem::path(o.out) / "trajectory.csv").string(),
                                         n, o.resume,
                                         [&](const experiment::TrajectoryRow& r) { tally.add(r); });
  // The first tick not written yet.
  std::uint64_t next = trajectory.next_tick();
  if (o.resume)
    log::info("recorder: resuming {} from tick {} ({} rows kept)", o.out, next, trajectory.rows());
  std::uint64_t skipped = 0;  // ticks whose world sample never came
  std::vector<dds::Inbox<msg::WorldState>::Item> s_items;
  std::vector<dds::Inbox<msg::WheelTorque>::Item> t_items;
  // What only the MCAP file keeps (checked like every input: a refused sample is counted, never
  // written).
  std::vector<dds::Inbox<msg::RobotPose>::Item> p_items;
  const auto take_bus = [&] {
    pose_inbox.drain(p_items, std::chrono::microseconds(0));
    for (const auto& it : p_items)
      if (const auto problem = inbound::check(it.data, bounds))
        refusals.add("echelon/robot_pose",
                     "robot " + std::to_string(it.data.robot_id()) + ": " + *problem);
      else if (it.data.tick() >= next)
        pose_at[it.data.tick()][it.data.robot_id()] = it.data;
    p_items.clear();
    // Requests and answers as they are: what a bad one said is part of the record.
    const auto each = [](auto& inbox, auto&& write) {
      std::vector<typename std::remove_reference_t<decltype(inbox)>::Item> items;
      inbox.drain(items, std::chrono::microseconds(0));
      for (const auto& it : items) write(it.data);
    };
    each(request_inbox, [&](const auto& m) { mcap->request(m, written_t); });
    each(status_inbox, [&](const auto& m) { mcap->status(m, written_t); });
    each(net_request_inbox, [&](const auto& m) { mcap->net_request(m, written_t); });
    each(net_status_inbox, [&](const auto& m) { mcap->net_status(m, written_t); });
  };

  // A tick is written once all its states and torques are in. States and torques come by
  // different readers, so a torque of tick k may arrive after states of later ticks; only when
  // states are 100 ticks further on is a missing torque taken as lost (a robot that died):
  // its row gets zeros and status 255.
  constexpr std::uint64_t kLostAfterTicks = 100;
  // Moves past ticks whose world sample is lost (with what came for them from the robots).
  auto skip_lost = [&] {
    if (state_at.empty() || state_at.begin()->first <= next) return;
    skipped += state_at.begin()->first - next;
    next = state_at.begin()->first;
    torque_at.erase(torque_at.begin(), torque_at.lower_bound(next));
    epoch_at.erase(epoch_at.begin(), epoch_at.lower_bound(next));
    world_at.erase(world_at.begin(), world_at.lower_bound(next));
    pose_at.erase(pose_at.begin(), pose_at.lower_bound(next));
  };
  auto flush = [&](bool everything) {
    // One writer's samples arrive in order: when a later tick is in and this one is not, this
    // one was dropped on the way (best effort, real time). Without this step a lost tick 0
    // left the whole recording empty (issue 19).
    skip_lost();
    while (state_at.count(next)) {
      const auto& st = state_at[next];
      const auto& tq = torque_at[next];
      const bool complete = st.size() == n && tq.size() == n;
      const bool lost = state_at.lower_bound(next + kLostAfterTicks) != state_at.end();
      if (!everything && !complete && !lost) break;
      // A plan the simulator has switched to reaches the recorder a moment later: wait for it.
      const formation::Plan* plan = formation::plan_with_epoch(plans, epoch_at[next]);
      if (!plan && epoch_at[next] != 0 && !everything) break;
      const double t = static_cast<double>(next) * period;
      tick_rows.clear();
      std::map<std::uint32_t, control::RobotMeasurement> measured;
      for (const auto& [id, m] : st) measured[id] = convert::to_measurement(m);
      const formation::StateLookup lookup =
          [&](std::uint32_t id) -> const control::RobotMeasurement* {
        const auto it = measured.find(id);
        return it == measured.end() ? nullptr : &it->second;
      };
      for (const auto& r : robots) {
        const auto s = st.find(r.id);
        if (s == st.end()) continue;
        const auto& m = s->second;
        experiment::TrajectoryRow row{
            next,   t,      r.id, m.x(), m.y(), m.phi(), m.speed(), m.yaw_rate(),
            m.wl(), m.wr(), 0,    0,     0,     0,       0,         experiment::kNoCommandStatus};
        if (const auto q = tq.find(r.id); q != tq.end()) {
          row.tau_l_nm = q->second.tau_l();
          row.tau_r_nm = q->second.tau_r();
          row.status = q->second.status();
          row.safety = q->second.safety();
          row.safety_change_nm = q->second.safety_change();
        }
        if (experiment::desired_position(r.id, t, plan, sc.run.leader_id, sc.run.path.get(), lookup,
                                         row.x_d_m, row.y_d_m))
          row.error_m = std::hypot(row.x_d_m - row.x_m, row.y_d_m - row.y_m);
        trajectory.append(row);
        if (mcap) tick_rows.push_back(row);
      }
      if (mcap) {
        // A plan goes in at the tick the world first names it (or a later one) in force.
        while (plans_written < plans.size() && plans[plans_written].epoch <= epoch_at[next])
          mcap->plan(convert::to_msg(plans[plans_written++]), t);
        if (const auto w = world_at.find(next); w != world_at.end())
          mcap->tick(w->second, tq, pose_at[next], tick_rows);
        written_t = t;
        world_at.erase(next);
        pose_at.erase(next);
      }
      state_at.erase(next);
      torque_at.erase(next);
      epoch_at.erase(next);
      ++next;
      skip_lost();
    }
  };

  const auto started = std::chrono::steady_clock::now();
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000));
  // The simulator starts the clock only once the recorder says it hears the world writer.
  const bool heard = ready::wait_for_writers(world_reader, 1, timeout);
  if (heard)
    ready::announce(p, topics, "echelon.recorder");
  else if (!dds::g_stop)
    log::error("recorder: the simulator's world writer did not appear within {} s",
               o.startup_timeout_s);
  bool sim_seen = false, sim_lost = false;
  // The simulator said it ran to the end: once it is gone, the ticks still missing were
  // dropped on the way (real time, best effort), not lost with it. (Heeded in real time only:
  // in lockstep every world sample is reliable, and one missing is a fault.)
  bool sim_finished = false;
  std::vector<dds::Inbox<msg::ServiceReady>::Item> words;
  // Since when the simulator's writer is unmatched (none: it is there).
  bool gone = false;
  std::chrono::steady_clock::time_point gone_since{};
  std::vector<formation::Arrival> arrivals;
  while (heard && !dds::g_stop && next <= final_tick) {
    // The simulator's state writer went away: nothing more will come.
    if (states.matched() > 0) sim_seen = true;
    const bool sim_gone = sim_seen && states.matched() == 0;
    // Poll rather than wake on every sample: the recorder is not in the control loop, and a
    // wake-up per tick would take CPU from the processes that are.
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    word_inbox.drain(words, std::chrono::microseconds(0));
    for (const auto& w : words)
      sim_finished = sim_finished || (!lockstep && w.data.name() == ready::kSimFinished);
    words.clear();
    states.drain(s_items, std::chrono::microseconds(0));
    for (auto& it : s_items)
      if (const auto problem = inbound::check(it.data, bounds)) {
        refusals.add("echelon/world", "tick " + std::to_string(it.data.tick()) + ": " + *problem);
      } else if (it.data.tick() >= next) {
        for (const auto& m : it.data.robots()) state_at[it.data.tick()][m.robot_id()] = m;
        epoch_at[it.data.tick()] = it.data.plan_epoch();
        // The radio channel's figures (metrics.json "channel") from its arrivals.
        if (!it.data.arrivals().empty()) {
          arrivals.clear();
          for (const auto& a : it.data.arrivals())
            arrivals.push_back({a.from_id(), a.to_id(), a.tick(), a.delay_us()});
          tally.add(arrivals);
        }
        if (mcap) world_at[it.data.tick()] = it.data;
      }
    s_items.clear();
    torques.drain(t_items, std::chrono::microseconds(0));
    for (auto& it : t_items)
      // A refused torque is recorded as the simulator applied it: no command.
      if (const auto problem = inbound::check(it.data, bounds))
        refusals.add("echelon/torque",
                     "robot " + std::to_string(it.data.robot_id()) + ": " + *problem);
      else if (it.data.tick() >= next)
        torque_at[it.data.tick()][it.data.robot_id()] = it.data;
    t_items.clear();
    plans::take(plan_inbox, plans, bounds, refusals);
    take_links();
    if (mcap) take_bus();
    // The schedule's plans must be in before the first row uses them.
    if (plans.size() < sc.run.plans.size()) {
      if (sim_gone || std::chrono::steady_clock::now() - started > std::chrono::seconds(60)) {
        log::error("recorder: the formation plans did not arrive");
        return 1;
      }
      continue;
    }
    flush(false);
    trajectory.flush();  // every 10 ms: a SIGKILL loses nothing written before it
    if (sim_gone && !gone) {
      gone = true;
      gone_since = std::chrono::steady_clock::now();
      if (mcap) mcap->flush();
      if (!sim_finished)
        log::warn(
            "recorder: the simulator went away at tick {} of {}: waiting up to {} s for it to "
            "come back",
            next, final_tick, o.sim_grace_s);
    }
    if (!sim_gone) gone = false;
    // Gone after its last word, or gone and not back in time (a restarted simulator resumes).
    if (sim_gone && (sim_finished || std::chrono::steady_clock::now() - gone_since >
                                         std::chrono::duration<double>(o.sim_grace_s))) {
      flush(true);  // what was queued when it left has just been taken in: write it all
      if (next <= final_tick && sim_finished) {
        log::warn(
            "recorder: the simulator finished; the world samples of its last {} tick(s) "
            "were dropped on the way",
            final_tick + 1 - next);
        skipped += final_tick + 1 - next;
        next = final_tick + 1;
      }
      sim_lost = next <= final_tick;
      if (sim_lost)
        log::error("recorder: the simulator went away at tick {} of {}", next, final_tick);
      break;
    }
  }
  if (dds::g_stop || next <= final_tick) flush(true);
  trajectory.flush();
  // The robots' last word on their links comes as they finish, just after the last tick.
  const auto linger = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (!dds::g_stop && std::chrono::steady_clock::now() < linger) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    take_links();
  }
  if (mcap) {
    for (; plans_written < plans.size(); ++plans_written)
      mcap->plan(convert::to_msg(plans[plans_written]), written_t);
    take_bus();
    mcap->close();
    if (!mcap->failed()) log::info("recorder: {} messages in {}/run.mcap", mcap->messages(), o.out);
  }
  refusals.log_totals();
  std::vector<results::LinkReport> link_list;
  for (const auto& [key, l] : links) link_list.push_back(l);
  results::write_metrics((std::filesystem::path(o.out) / "metrics.json").string(), sc, tally,
                         lockstep ? "dds-lockstep" : "dds-realtime", link_list,
                         dds::g_stop ? dds::stop_reason()
                         : sim_lost  ? "simulator lost"
                                     : "finished");
  if (trajectory.rows() == 0) {
    // A lost experiment must not pass for a short one.
    log::error(
        "recorder: recorded NOTHING: no world sample reached the recorder ({} world "
        "writer(s) and {} torque writer(s) matched at the end); empty files in {}",
        states.matched(), torques.matched(), o.out);
    return dds::g_stop ? 130 : 1;
  }
  if (skipped > 0)
    log::warn("recorder: {} of {} ticks had no world sample (dropped on the way)", skipped, next);
  log::info("recorded {} rows ({} ticks) in {}", trajectory.rows(), next - skipped, o.out);
  log::resources("recorder");
  return dds::g_stop ? 130 : (heard ? 0 : 1);
}

}  // namespace echelon::service
