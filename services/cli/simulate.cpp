// echelon simulate: open-loop runs of one robot that anyone can check against a reference.
#include <CLI/CLI.hpp>

#include <memory>

#include "commands.hpp"
#include "echelon/common/csv.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/simulator/open_loop.hpp"

namespace echelon::cli {

namespace {

int g_exit_status = 0;

struct SimulateOptions {
  std::vector<double> torque;
  std::string torque_file;
  std::vector<double> wheel_speed;
  double duration_s = 0.0;
  double dt_s = 0.001;
  double sample_s = 0.01;
  std::string model = "first-principles";
  double r_m = 0.1;
  std::string out;
};

void run_simulate(const SimulateOptions& o) {
  sim::RobotParams params = sim::RobotParams::table1();
  params.wheel_radius_m = o.r_m;
  const sim::RobotModel model(params, sim::parse_model_variant(o.model));

  sim::OpenLoopInput input;
  if (!o.torque.empty()) {
    input.mode = sim::InputMode::kTorque;
    input.torque.rows = {{0.0, {o.torque[0], o.torque[1]}}};
  } else if (!o.torque_file.empty()) {
    input.mode = sim::InputMode::kTorque;
    input.torque = csv::read_torque_schedule(o.torque_file);
  } else {
    input.mode = sim::InputMode::kWheelSpeed;
    input.wheel_rates = {o.wheel_speed[0], o.wheel_speed[1]};
  }
  const auto result = sim::run_open_loop(model, input, o.duration_s, o.dt_s, o.sample_s);
  csv::write_trajectory(o.out, result.samples);
  if (result.counters.saturated > 0)
    log::warn("{} of {} torque samples exceeded the {} N m limit and were saturated",
              result.counters.saturated, result.counters.accepted + result.counters.saturated,
              model.max_torque_nm());
  log::info("wrote {} samples ({} model, r = {} m) to {}", result.samples.size(), o.model, o.r_m,
            o.out);
}

}  // namespace

int exit_status() { return g_exit_status; }
void set_exit_status(int status) { g_exit_status = status; }

void add_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Open-loop run of one robot from rest at the origin; writes t,x0,y0,phi,xc,yc,wl,wr");
  auto* torque = cmd->add_option("--torque", o->torque, "constant wheel torques TL,TR in N m")
                     ->delimiter(',')
                     ->expected(2);
  auto* file = cmd->add_option("--torque-file", o->torque_file,
                               "CSV with header t,tau_l,tau_r, linearly interpolated")
                   ->check(CLI::ExistingFile);
  auto* speed =
      cmd->add_option("--wheel-speed", o->wheel_speed, "prescribed wheel rates WL,WR in rad/s")
          ->delimiter(',')
          ->expected(2);
  torque->excludes(file)->excludes(speed);
  file->excludes(speed);
  cmd->add_option("--duration", o->duration_s, "simulated time in s")->required();
  cmd->add_option("--dt", o->dt_s, "integration step in s")->capture_default_str();
  cmd->add_option("--sample", o->sample_s, "output period in s")->capture_default_str();
  cmd->add_option("--model", o->model, "dynamics variant")
      ->check(CLI::IsMember({"first-principles", "paper"}))
      ->capture_default_str();
  cmd->add_option("--r", o->r_m, "wheel radius in m")->capture_default_str();
  cmd->add_option("--out", o->out, "output CSV")->required();
  cmd->callback([o, torque, file, speed] {
    if ((torque->count() > 0) + (file->count() > 0) + (speed->count() > 0) != 1)
      throw InputError("simulate: give exactly one of --torque, --torque-file, --wheel-speed");
    run_simulate(*o);
  });
}

}  // namespace echelon::cli
