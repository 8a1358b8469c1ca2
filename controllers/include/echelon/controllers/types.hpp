// What the controllers see of the world: plain values, no middleware, no simulator types.
#pragma once

#include <cmath>
#include <cstdint>

namespace echelon::control {

// A robot as measured: axle midpoint p0, heading, forward speed of p0 and yaw rate.
struct RobotMeasurement {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

// Desired place of a follower in its reference robot's frame (x forward, y left).
struct FormationOffset {
  double distance_m = 0.0;
  double angle_rad = 0.0;  // pi = straight behind
  bool operator==(const FormationOffset&) const = default;
};

struct WheelTorqueCommand {
  double left_nm = 0.0;
  double right_nm = 0.0;
};

struct WheelSpeedCommand {
  double left_radps = 0.0;
  double right_radps = 0.0;
};

enum class CommandStatus : std::uint8_t {
  kOk,
  kBrakingInvalidInput,  // a NaN or infinite input: braking
  kBrakingStaleInput,    // the reference data is too old: braking
};

const char* to_string(CommandStatus status);

// Angle wrapped to (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * M_PI;
  if (a > -M_PI && a <= M_PI) return a;  // the common cases, without a division
  if (a > M_PI && a <= 3.0 * M_PI) return a - kTwoPi;
  if (a > -3.0 * M_PI && a <= -M_PI) return a + kTwoPi;
  a = std::fmod(a + M_PI, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - M_PI;
}

inline bool finite(const RobotMeasurement& m) {
  return std::isfinite(m.x_m) && std::isfinite(m.y_m) && std::isfinite(m.heading_rad) &&
         std::isfinite(m.speed_mps) && std::isfinite(m.yaw_rate_radps);
}

// First-order filtered ("dirty") derivative: d/dt through 1 / (tau s + 1), discretized with
// the backward Euler rule, so noisy inputs do not make the tables chatter.
class DirtyDerivative {
 public:
  void reset() { primed_ = false, rate_ = 0.0; }
  // `delta` is x_k - x_{k-1} (wrapped by the caller for angles).
  double update_delta(double delta, double dt, double tau) {
    if (dt != dt_ || tau != tau_) {  // the coefficients change only with dt or tau
      dt_ = dt, tau_ = tau;
      a_ = tau / (tau + dt);
      b_ = (1.0 - a_) / dt;
    }
    rate_ = a_ * rate_ + b_ * delta;
    return rate_;
  }
  double update(double x, double dt, double tau) {
    if (!primed_) {
      primed_ = true;
      last_ = x;
      return rate_;
    }
    const double delta = x - last_;
    last_ = x;
    return update_delta(delta, dt, tau);
  }
  double rate() const { return rate_; }

 private:
  bool primed_ = false;
  double last_ = 0.0;
  double rate_ = 0.0;
  double dt_ = 0.0, tau_ = 0.0, a_ = 0.0, b_ = 0.0;
};

}  // namespace echelon::control
