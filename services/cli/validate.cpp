// echelon validate: the model against MuJoCo on the cases of the paper's Section 3.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "echelon/common/csv.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/validation/cases.hpp"
#include "echelon/validation/mujoco_robot.hpp"

namespace echelon::cli {

namespace {

struct ValidateOptions {
  std::string out = "results/validation";
  std::string model = "first-principles";
  std::vector<std::string> approaches = {"indirect", "direct"};
  double dt_s = 0.0005;
  double sample_s = 0.01;
  // Stated tolerances (docs/validation.md explains what the residual comes from).
  double position_tolerance_m = 0.01;
  double heading_tolerance_rad = 0.005;
};

void run_validate(const ValidateOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out);
  const sim::RobotParams params = sim::RobotParams::table1();
  const sim::RobotModel model(params, sim::parse_model_variant(o.model));

  std::printf("%-22s %-9s %14s %14s %14s  %s\n", "case", "approach", "max pos dev m",
              "max head dev", "final pos m", "verdict");
  bool all_pass = true;
  for (const auto& c : validation::paper_cases()) {
    const auto ours = sim::run_open_loop(model, c.input, c.duration_s, o.dt_s, o.sample_s);
    csv::write_trajectory((fs::path(o.out) / (c.name + "-model.csv")).string(), ours.samples);
    for (const auto& name : o.approaches) {
      const auto approach = name == "direct" ? validation::ContactApproach::kDirect
                                             : validation::ContactApproach::kIndirect;
      auto opts = validation::MujocoOptions::defaults(approach);
      opts.timestep_s = o.dt_s;
      const auto engine =
          validation::run_mujoco_open_loop(params, opts, c.input, c.duration_s, o.sample_s);
      csv::write_trajectory((fs::path(o.out) / (c.name + "-mujoco-" + name + ".csv")).string(),
                            engine.samples);
      const auto dev = validation::compare(ours.samples, engine.samples);
      const bool pass = dev.max_position_m <= o.position_tolerance_m &&
                        dev.max_heading_rad <= o.heading_tolerance_rad;
      all_pass = all_pass && pass;
      std::printf("%-22s %-9s %14.6f %14.6f %14.6f  %s\n", c.name.c_str(), name.c_str(),
                  dev.max_position_m, dev.max_heading_rad, dev.final_position_m,
                  pass ? "ok" : "EXCEEDS TOLERANCE");
    }
  }
  for (const char* mode : {"torque", "wheel-speed"}) {
    std::ofstream xml(fs::path(o.out) / (std::string("robot-") + mode + ".xml"));
    xml << validation::robot_mjcf(
        params, validation::MujocoOptions::defaults(validation::ContactApproach::kIndirect),
        std::string(mode) == "torque" ? sim::InputMode::kTorque : sim::InputMode::kWheelSpeed);
  }
  std::printf("tolerance: position %.3f m, heading %.3f rad; trajectories in %s\n",
              o.position_tolerance_m, o.heading_tolerance_rad, o.out.c_str());
  if (!all_pass) set_exit_status(1);
}

}  // namespace

void add_validate(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Compare the model with a MuJoCo multi-body robot on the paper's Figs. 3-6 cases");
  cmd->add_option("--out", o->out, "folder for the trajectories (CSV) and MJCF models")
      ->capture_default_str();
  cmd->add_option("--model", o->model, "dynamics variant")
      ->check(CLI::IsMember({"first-principles", "paper"}))
      ->capture_default_str();
  cmd->add_option("--approach", o->approaches, "MuJoCo contact approaches")
      ->check(CLI::IsMember({"indirect", "direct"}))
      ->delimiter(',');
  cmd->add_option("--dt", o->dt_s, "step of both simulators in s")->capture_default_str();
  cmd->add_option("--sample", o->sample_s, "comparison period in s")->capture_default_str();
  cmd->add_option("--position-tolerance", o->position_tolerance_m, "m")->capture_default_str();
  cmd->add_option("--heading-tolerance", o->heading_tolerance_rad, "rad")->capture_default_str();
  cmd->callback([o] { run_validate(*o); });
}

}  // namespace echelon::cli
