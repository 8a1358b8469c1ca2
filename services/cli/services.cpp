// The service subcommands (sim, robot, manager, record), the main job (run) and the
// latency/loss experiments (sweep).
#include <CLI/CLI.hpp>

#include <array>
#include <memory>
#include <string>

#include "../monitor/monitor_service.hpp"
#include "../ros2/ros2_bridge.hpp"
#include "../run/launcher.hpp"
#include "../sweep/sweep.hpp"
#include "checks.hpp"
#include "commands.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/service.hpp"

namespace echelon::cli {

namespace {

void common_options(CLI::App* cmd, service::Options& o) {
  cmd->add_option("--scenario", o.scenario, "resolved scenario file (echelon run writes one)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", o.domain, "DDS domain id")
      ->required()
      ->check(CLI::Range(0u, dds::kMaxDomain));
  cmd->add_option("--qos", o.qos,
                  "QoS profiles file (default: $ECHELON_QOS or deploy/qos/loopback.xml)");
  cmd->add_option("--startup-timeout", o.startup_timeout_s, "s to wait for the other services")
      ->capture_default_str();
  cmd->add_option("--sim-grace", o.sim_grace_s,
                  "s to wait for a simulator that went away mid-run to come back (restarted)")
      ->capture_default_str();
}

// What an agent's process takes besides the common options (echelon robot, echelon robots).
void agent_options(CLI::App* cmd, service::Options& o) {
  cmd->add_flag("--resume", o.resume,
                "a restarted agent: joins the running domain on ports of its own");
  cmd->add_option("--torque-readers", o.torque_readers,
                  "readers of each robot's torques to wait for before the first tick")
      ->capture_default_str();
  cmd->add_option("--dead-after", o.dead_robot_timeout_s,
                  "lockstep: a peer's pose is waited for half this long before it is taken as gone "
                  "(the simulator's --dead-after)")
      ->capture_default_str();
}

}  // namespace

void add_services(CLI::App& app) {
  auto o = std::make_shared<service::Options>();
  auto* sim = app.add_subcommand("sim", "Service: the simulator of every robot's dynamics");
  common_options(sim, *o);
  sim->add_option("--extra-readers", o->extra_state_readers,
                  "state readers to wait for besides the robots (recorder, manager)")
      ->capture_default_str();
  sim->add_option("--dead-after", o->dead_robot_timeout_s,
                  "lockstep: s without a torque before a robot is declared dead")
      ->capture_default_str();
  sim->add_option(
      "--checkpoint", o->checkpoint_dir,
      "folder to checkpoint the world into every tick (echelon run: the results folder)");
  sim->add_flag("--resume", o->resume,
                "a restarted simulator: go on from the newest checkpoint in --checkpoint");
  sim->callback([o] {
    dds::install_stop_handlers();
    set_exit_status(service::run_sim(*o));
  });

  auto* robot = app.add_subcommand("robot", "Service: one robot's agent (leader or follower)");
  common_options(robot, *o);
  robot->add_option("--id", o->robot_id, "robot id")->required();
  agent_options(robot, *o);
  robot->callback([o] {
    dds::install_stop_handlers();
    set_exit_status(service::run_robot(*o));
    log::resources("robot " + std::to_string(o->robot_id));
  });

  auto ids = std::make_shared<std::string>();
  auto* robots = app.add_subcommand(
      "robots", "Service: several robots' agents in one process, each its own DDS participant");
  common_options(robots, *o);
  robots->add_option("--ids", *ids, "robot ids: 0-3,7")->required();
  agent_options(robots, *o);
  robots->callback([o, ids] {
    dds::install_stop_handlers();
    set_exit_status(service::run_robots(*o, service::parse_ids(*ids)));
    log::resources("robots " + *ids);
  });

  auto* manager = app.add_subcommand("manager", "Service: the formation manager");
  common_options(manager, *o);
  manager->add_flag("--resume", o->resume,
                    "a restarted manager: takes the plans in force from the simulator and counts "
                    "its epochs on from them");
  manager->callback([o] {
    dds::install_stop_handlers();
    set_exit_status(service::run_manager(*o));
  });

  auto* record = app.add_subcommand("record", "Service: writes trajectory.csv and metrics.json");
  common_options(record, *o);
  record->add_option("--out", o->out, "results folder")->required();
  record->add_flag("--resume", o->resume,
                   "continue the trajectory.csv already in --out (a restarted recorder; the ticks "
                   "missed meanwhile are a gap)");
  record->add_flag("--mcap", o->mcap,
                   "also write everything on the bus to run.mcap in --out (CDR with the IDL as "
                   "schema, plus Foxglove's scene, transforms and the trajectory rows; "
                   "docs/recording.md)");
  record->callback([o] {
    dds::install_stop_handlers();
    set_exit_status(service::run_record(*o));
  });

  auto m = std::make_shared<monitor::Options>();
  auto* mon = app.add_subcommand(
      "monitor",
      "A web page of a running fleet (robots to scale, errors, plan, links; switch the "
      "formation, change links), or of a finished run with --replay");
  mon->add_option("--domain", m->domain, "the run's DDS domain id")
      ->check(CLI::Range(0u, dds::kMaxDomain));
  mon->add_option("--listen", m->listen, "IPv4-ADDRESS:PORT to serve on (port 0: any free one)")
      ->capture_default_str();
  mon->add_option("--scenario", m->scenario,
                  "the run's scenario (the leader's path, the outlines, the checks of samples)")
      ->check(CLI::ExistingFile);
  mon->add_option("--replay", m->replay, "a results folder to replay instead (echelon run --out)")
      ->check(CLI::ExistingDirectory);
  mon->add_option("--qos", m->qos, "QoS profiles file");
  mon->add_option("--timeout", m->timeout_s, "s a request from the page waits for its answer")
      ->capture_default_str()
      ->check(seconds(true));
  mon->callback([m, mon] {
    if (m->replay.empty() && mon->count("--domain") == 0)
      throw InputError(
          "monitor: --domain (a running fleet) or --replay (a results folder) is required");
    dds::install_stop_handlers();
    set_exit_status(monitor::run(*m));
  });

  auto b = std::make_shared<ros2::Options>();
  auto* bridge = app.add_subcommand(
      "ros2-bridge",
      "The fleet as ROS 2 sees it: rt/robot_N/odom, rt/tf, rt/clock, formation markers; "
      "formation switches from rt/formation/request (docs/ros2.md)");
  bridge->add_option("--domain", b->domain, "the fleet's DDS domain id")
      ->required()
      ->check(CLI::Range(0u, dds::kMaxDomain));
  bridge
      ->add_option("--ros-domain", b->ros_domain,
                   "ROS 2's domain (ROS_DOMAIN_ID; default: the fleet's)")
      ->check(CLI::Range(0, static_cast<int>(dds::kMaxDomain)));
  bridge->add_flag(
      "--ros-plain", b->ros_plain,
      "with --security and --ros-domain: the ROS 2 side without security, for ROS 2 nodes "
      "outside the fleet's PKI (they read the fleet in clear and may request switches)");
  bridge
      ->add_option("--scenario", b->scenario,
                   "the run's scenario (outlines, the leader's path, the checks of samples)")
      ->check(CLI::ExistingFile);
  bridge->add_option("--qos", b->qos, "QoS profiles file");
  bridge
      ->add_option("--max-rate", b->max_rate_hz,
                   "Hz: odometry, transforms and clock at most this often")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  bridge->add_option("--markers-rate", b->markers_hz, "Hz: the formation's markers")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0));
  bridge->add_option("--fixed-frame", b->fixed_frame, "the world's frame id")
      ->capture_default_str();
  bridge
      ->add_option("--timeout", b->timeout_s,
                   "s a forwarded request waits for the manager's answer")
      ->capture_default_str()
      ->check(seconds(true));
  bridge->callback([b] {
    dds::install_stop_handlers();
    set_exit_status(ros2::run(*b));
  });

  auto r = std::make_shared<run::Options>();
  auto* run = app.add_subcommand(
      "run",
      "Run a scenario: simulator, manager, recorder and one process per robot over DDS "
      "(or --in-process), results in --out");
  run->add_option("scenario", r->scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--out", r->out, "results folder")->required();
  run->add_flag("--in-process", r->in_process, "compose the same cores in this process, no DDS");
  run->add_flag("--mcap", r->mcap, "the recorder also writes run.mcap (echelon record --mcap)")
      ->excludes("--in-process");
  run->add_option("--domain", r->domain, "DDS domain id (default: picked from the process id)")
      ->check(CLI::Range(1u, dds::kMaxDomain));
  run->add_option("--qos", r->qos, "QoS profiles file");
  run->add_option("--hosts", r->hosts,
                  "host file: which service runs on which host, and how (docs/deployment.md)")
      ->check(CLI::ExistingFile)
      ->excludes("--in-process");
  run->add_option("--robots-per-process", r->robots_per_process,
                  "robots' agents per process (echelon robots; default 1: a process per robot)")
      ->capture_default_str()
      ->check(CLI::Range(1, service::kMaxAgentsPerProcess));
  run->add_option("--startup-timeout", r->startup_timeout_s,
                  "s each service waits for the others to be discovered (default 30; a large "
                  "fleet on few cores needs more)")
      ->check(CLI::Range(1.0, 86400.0));
  run->add_option("--timeout", r->timeout_s, "s before the run is stopped (default from duration)")
      ->check(seconds(true));
  run->add_option("--seed", r->seed, "replace the scenario's seed (initial poses, link noise)")
      ->check(whole_number());
  run->callback([r, &app] {
    r->log_level = app.get_option("--log-level")->as<std::string>();
    set_exit_status(run::run(*r));
  });

  auto s = std::make_shared<sweep::Options>();
  auto texts = std::make_shared<std::array<std::string, 3>>();
  auto* sw = app.add_subcommand(
      "sweep",
      "A scenario over a grid of delays and losses on every robot-to-robot link, over "
      "seeds, with and without delay compensation: sweep.csv and heatmaps in --out");
  sw->add_option("scenario", s->scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sw->add_option("--out", s->out, "results folder")->required();
  sw->add_option("--delay-ms", (*texts)[0], "one-way delays, ms (default 0,10,20,50,100,200)");
  sw->add_option("--loss", (*texts)[1], "loss probabilities (default 0,0.05,0.1,0.2,0.3,0.5)");
  sw->add_option("--seeds", (*texts)[2], "seeds: 1-20 (default) or 1,4,9");
  sw->add_option("--model", s->model, "sim (sim-time link model, in process) or transport")
      ->capture_default_str();
  sw->add_option("--compensation", s->compensation, "on, off or both")->capture_default_str();
  sw->add_option("--jobs", s->jobs, "parallel runs (default: one per core; transport: 1)");
  sw->add_option("--domain", s->domain,
                 "transport: DDS domain of the first parallel run "
                 "(the next ones count up; default: picked)")
      ->check(CLI::Range(1u, dds::kMaxDomain));
  sw->add_option("--qos", s->qos, "transport: QoS profiles file for the runs");
  sw->add_flag("!--no-plots", s->plots, "write sweep.csv only");
  sw->callback([s, texts] {
    if (!(*texts)[0].empty()) s->delays_ms = sweep::parse_list((*texts)[0], "--delay-ms");
    if (!(*texts)[1].empty()) s->losses = sweep::parse_list((*texts)[1], "--loss");
    if (!(*texts)[2].empty()) s->seeds = sweep::parse_seeds((*texts)[2]);
    set_exit_status(sweep::run(*s));
  });
}

}  // namespace echelon::cli
