#include "echelon/simulator/open_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace echelon::sim {

WheelTorque TorqueSchedule::at(double t) const {
  if (rows.empty()) return {};
  if (t <= rows.front().t_s) return rows.front().torque;
  if (t >= rows.back().t_s) return rows.back().torque;
  const auto hi = std::upper_bound(rows.begin(), rows.end(), t,
                                   [](double value, const Row& row) { return value < row.t_s; });
  const Row& b = *hi;
  const Row& a = *(hi - 1);
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  return {a.torque.left_nm + f * (b.torque.left_nm - a.torque.left_nm),
          a.torque.right_nm + f * (b.torque.right_nm - a.torque.right_nm)};
}

void TorqueSchedule::check() const {
  if (rows.empty()) throw std::invalid_argument("torque schedule has no rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    if (!std::isfinite(row.t_s) || !std::isfinite(row.torque.left_nm) ||
        !std::isfinite(row.torque.right_nm))
      throw std::invalid_argument("torque schedule row " + std::to_string(i + 1) +
                                  ": value is not a finite number");
    if (i > 0 && row.t_s <= rows[i - 1].t_s)
      throw std::invalid_argument("torque schedule row " + std::to_string(i + 1) +
                                  ": time must increase strictly");
  }
}

namespace {

TrajectorySample sample_of(const RobotModel& model, const RobotState& s, double t) {
  return {t, s.x0_m, s.y0_m, s.phi_rad, com_x(model, s), com_y(model, s), s.wl_radps, s.wr_radps};
}

long steps_in(double span, double dt, const char* what) {
  const double n = span / dt;
  const long rounded = std::lround(n);
  if (std::abs(n - static_cast<double>(rounded)) > 1e-6 * std::max(1.0, n))
    throw std::invalid_argument(std::string(what) + " must be a whole number of steps of dt");
  return rounded;
}

}  // namespace

OpenLoopResult run_open_loop(const RobotModel& model, const OpenLoopInput& input, double duration_s,
                             double dt_s, double sample_s, RobotState initial) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("duration must be > 0");
  if (!(dt_s > 0.0)) throw std::invalid_argument("dt must be > 0");
  if (!(sample_s > 0.0)) throw std::invalid_argument("sample period must be > 0");
  if (input.mode == InputMode::kTorque) input.torque.check();
  if (input.mode == InputMode::kWheelSpeed && (!std::isfinite(input.wheel_rates.left_radps) ||
                                               !std::isfinite(input.wheel_rates.right_radps)))
    throw std::invalid_argument("wheel speeds must be finite numbers");

  const long steps = steps_in(duration_s, dt_s, "duration");
  const long every = steps_in(sample_s, dt_s, "sample period");

  OpenLoopResult result;
  result.samples.reserve(static_cast<std::size_t>(steps / every + 1));
  RobotState s = initial;
  // Prescribed wheel rates hold from t = 0: the first sample has them too (it had the initial
  // state's, zero, although the robot was already moving at them).
  if (input.mode == InputMode::kWheelSpeed) {
    s.wl_radps = input.wheel_rates.left_radps;
    s.wr_radps = input.wheel_rates.right_radps;
  }
  result.samples.push_back(sample_of(model, s, 0.0));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    if (input.mode == InputMode::kWheelSpeed) {
      step_wheel_speed(model, s, input.wheel_rates.left_radps, input.wheel_rates.right_radps, dt_s);
    } else {
      TorqueSegment seg;
      for (auto [when, out] : {std::pair{t, &seg.begin}, std::pair{t + dt_s, &seg.end}}) {
        switch (admit_torque(model, input.torque.at(when), *out)) {
          case CommandResult::kAccepted:
            ++result.counters.accepted;
            break;
          case CommandResult::kSaturated:
            ++result.counters.saturated;
            break;
          case CommandResult::kRefused:
            ++result.counters.refused;
            break;
        }
      }
      step_torque(model, s, seg, {}, t, dt_s);
    }
    if ((k + 1) % every == 0)
      result.samples.push_back(sample_of(model, s, static_cast<double>(k + 1) * dt_s));
  }
  return result;
}

}  // namespace echelon::sim
