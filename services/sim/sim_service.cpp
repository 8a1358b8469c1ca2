// echelon sim: owns the world of robots, publishes every robot's state each tick and applies
// the torques it receives. Lockstep: a tick is stepped only when every live robot's torque for
// it has arrived. Real time: ticks follow the wall clock and the newest torque within its
// lifespan is applied (zero otherwise).
#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "echelon.h"
#include "echelonPubSubTypes.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"

namespace echelon::service {

namespace {

using Clock = std::chrono::steady_clock;

struct Command {
  std::uint64_t tick = 0;
  double tau_l = 0.0, tau_r = 0.0;
  bool valid = false;
};

}  // namespace

int run_sim(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  const auto& robots = sc.run.robots;
  const std::size_t n = robots.size();
  std::vector<sim::RobotModel> models;
  std::vector<sim::RobotState> initial;
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) {
    models.push_back(robots[i].model);
    initial.push_back(robots[i].initial);
    index[robots[i].id] = i;
  }
  sim::World world(models, initial, sim::InputMode::kTorque, sc.run.torque_profile);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& d : robots[i].disturbances) world.add_disturbance(i, d);

  const bool lockstep = sc.mode == TimingMode::kLockstep;
  // Inboxes outlive the participant: its listeners may run until it is deleted.
  dds::Inbox<msg::WheelTorque> torques;
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.sim");
  const auto topics = dds::make_topics(p);
  auto* writer = p.writer(topics.state, lockstep ? "echelon.state.lockstep" : "echelon.state.realtime");
  p.reader(topics.torque, "echelon.torque", &torques);

  // Start when every robot, the recorder and the manager listen (states are volatile: a reader
  // that matches late misses tick 0), and every robot's torque writer is up.
  const int readers = static_cast<int>(n) + o.extra_state_readers;
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000));
  if (!dds::Participant::wait_for_readers(writer, readers, timeout)) {
    log::error("only some of the {} expected state readers appeared within {} s", readers,
               o.startup_timeout_s);
    return 1;
  }
  const auto start_deadline = Clock::now() + timeout;
  while (torques.matched() < static_cast<int>(n) && Clock::now() < start_deadline &&
         !dds::g_stop)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (torques.matched() < static_cast<int>(n)) {
    log::error("only {} of {} robot agents appeared within {} s", torques.matched(), n,
               o.startup_timeout_s);
    return 1;
  }
  log::info("{} robots up: {} run of {} s", n, lockstep ? "lockstep" : "real-time",
            sc.run.duration_s);

  const double period = sc.run.control_period_s;
  const double h = period / sc.run.physics_substeps;
  const auto ticks = static_cast<std::uint64_t>(std::llround(sc.run.duration_s / period));
  const auto lifespan_ticks = static_cast<std::uint64_t>(std::ceil(sc.torque_lifespan_s / period));
  std::vector<Command> latest(n);
  std::vector<bool> live(n, true);
  std::map<dds::fdds::InstanceHandle_t, std::size_t> publisher_of;
  std::vector<dds::Inbox<msg::WheelTorque>::Item> items;
  const auto wall_start = Clock::now();
  auto last_report = wall_start;

  auto absorb = [&](std::uint64_t tick) {
    for (auto& item : items) {
      const auto it = index.find(item.data.robot_id());
      if (it == index.end()) continue;  // a stranger on our domain
      const std::size_t i = it->second;
      publisher_of[item.publication] = i;
      if (!live[i]) {
        live[i] = true;
        log::info("robot {} is back", item.data.robot_id());
      }
      if (item.data.tick() <= tick && (!latest[i].valid || item.data.tick() >= latest[i].tick))
        latest[i] = {item.data.tick(), item.data.tau_l(), item.data.tau_r(), true};
    }
    items.clear();
    for (const auto& handle : torques.lost()) {
      const auto it = publisher_of.find(handle);
      if (it != publisher_of.end() && live[it->second]) {
        live[it->second] = false;
        log::warn("robot {} left: zero torque from now on", robots[it->second].id);
      }
    }
  };

  std::vector<double> loop_us;  // lockstep: publishing tick k -> holding every torque of tick k
  loop_us.reserve(ticks + 1);
  for (std::uint64_t k = 0; k <= ticks && !dds::g_stop; ++k) {
    const double t = static_cast<double>(k) * period;
    const auto published = Clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      msg::RobotState m =
          convert::to_msg(robots[i].id, k, t, models[i], world.state(i), world.counters(i));
      writer->write(&m);
    }
    if (lockstep) {
      const auto deadline =
          Clock::now() + std::chrono::milliseconds(static_cast<int>(o.dead_robot_timeout_s * 1000));
      while (!dds::g_stop) {
        torques.drain(items, std::chrono::milliseconds(20));
        absorb(k);
        bool complete = true;
        for (std::size_t i = 0; i < n; ++i)
          if (live[i] && !(latest[i].valid && latest[i].tick == k)) complete = false;
        if (complete) {
          loop_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - published).count());
          break;
        }
        if (Clock::now() > deadline) {
          for (std::size_t i = 0; i < n; ++i)
            if (live[i] && !(latest[i].valid && latest[i].tick == k)) {
              live[i] = false;
              log::warn("robot {} sent no torque for tick {} within {} s: zero torque", robots[i].id,
                        k, o.dead_robot_timeout_s);
            }
          break;
        }
      }
    } else {
      const auto next = wall_start + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>((t + period) /
                                                                       sc.realtime_factor));
      while (Clock::now() < next && !dds::g_stop) {
        torques.drain(items, std::chrono::duration_cast<std::chrono::microseconds>(next - Clock::now()));
        absorb(k);
      }
    }
    if (lockstep && sc.realtime_factor > 0.0)  // paced lockstep: no faster than the factor
      std::this_thread::sleep_until(
          wall_start + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>((t + period) / sc.realtime_factor)));
    if (k == ticks) break;
    for (std::size_t i = 0; i < n; ++i) {
      const Command& c = latest[i];
      const bool fresh = lockstep ? (live[i] && c.valid && c.tick == k)
                                  : (c.valid && k - c.tick <= lifespan_ticks);
      world.set_torque(i, fresh ? sim::WheelTorque{c.tau_l, c.tau_r} : sim::WheelTorque{});
    }
    for (int j = 0; j < sc.run.physics_substeps; ++j) world.step(h);
    if (Clock::now() - last_report > std::chrono::seconds(2)) {
      last_report = Clock::now();
      const double wall = std::chrono::duration<double>(last_report - wall_start).count();
      log::info("t = {:.1f} / {:.0f} s ({:.0f} x real time)", t, sc.run.duration_s, t / wall);
    }
  }
  // Let every reader (the recorder above all) acknowledge the last states before the writer
  // goes away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  log::info("done: {:.0f} s simulated in {:.2f} s ({:.0f} x real time)", sc.run.duration_s, wall,
            sc.run.duration_s / wall);
  if (loop_us.size() > 10) {
    std::sort(loop_us.begin(), loop_us.end());
    const auto at = [&](double q) { return loop_us[static_cast<std::size_t>(q * (loop_us.size() - 1))]; };
    log::info("control loop over DDS, {} robots, {} ticks: median {:.1f} us, p99 {:.1f} us", n,
              loop_us.size(), at(0.5), at(0.99));
  }
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
