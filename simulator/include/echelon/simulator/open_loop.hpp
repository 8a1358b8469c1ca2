// Open-loop runs of one robot from rest: the engine behind `echelon simulate` and the model
// side of `echelon validate`.
#pragma once

#include <string>
#include <vector>

#include "echelon/simulator/world.hpp"

namespace echelon::sim {

// Piecewise-linear torque table (t ascending); held constant before the first and after the
// last row. One row is a constant torque.
struct TorqueSchedule {
  struct Row {
    double t_s;
    WheelTorque torque;
  };
  std::vector<Row> rows;

  WheelTorque at(double t) const;
  // Throws std::invalid_argument naming the row when times are not strictly increasing or a
  // value is not finite.
  void check() const;
};

struct OpenLoopInput {
  InputMode mode = InputMode::kTorque;
  TorqueSchedule torque;   // kTorque
  WheelRates wheel_rates;  // kWheelSpeed, held for the whole run
};

struct TrajectorySample {
  double t_s, x0_m, y0_m, phi_rad, xc_m, yc_m, wl_radps, wr_radps;
};

struct OpenLoopResult {
  std::vector<TrajectorySample> samples;
  CommandCounters counters;
};

// Runs from rest at the origin (phi = 0) for duration_s with integration step dt_s, sampling
// every sample_s from t = 0. The torque is linearly interpolated inside each step. Throws
// std::invalid_argument for a non-positive duration, step or sample period.
OpenLoopResult run_open_loop(const RobotModel& model, const OpenLoopInput& input, double duration_s,
                             double dt_s, double sample_s, RobotState initial = {});

}  // namespace echelon::sim
