// Reference paths for the leader: a geometry parameterized by arc length and a speed profile
// in time. Built once from plain specs (a scenario's leader.path, read by
// services/common/src/scenario.cpp); sampling allocates nothing.
#pragma once

#include <string>
#include <vector>

namespace echelon::control {

// Where the reference robot should be at time t, and how it moves.
struct PathSample {
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;  // tangent of the path (the robot faces it even when reversing)
  double speed_mps = 0.0;    // signed: negative drives the path backward
  double yaw_rate_radps = 0.0;
  double accel_mps2 = 0.0;
  double yaw_accel_radps2 = 0.0;
  double arc_length_m = 0.0;
};

struct GeometrySpec {
  enum class Kind { kLine, kCircle, kLemniscate, kSine, kPolyline };
  Kind kind = Kind::kLine;
  double x_m = 0.0, y_m = 0.0;  // start point
  double heading_rad = 0.0;     // start heading (a polyline starts along its first segment)
  double radius_m = 0.0;        // circle radius (> 0: turns left, < 0: turns right); fillets
  double length_m = 0.0;        // line length; sine: length along its axis
  double amplitude_m = 0.0;     // sine amplitude; lemniscate half-length
  double wavelength_m = 0.0;    // sine
  std::vector<std::pair<double, double>> points;  // polyline vertices (after the start point)
};

// Piecewise-linear speed v(t) through (t, v) knots; constant before the first and after the last.
struct SpeedProfile {
  std::vector<std::pair<double, double>> knots;
};

class ReferencePath {
 public:
  // Throws std::invalid_argument naming the bad field.
  ReferencePath(const GeometrySpec& geometry, const SpeedProfile& speed);

  PathSample sample(double t_s) const;
  double length_m() const { return s_.back(); }
  // Arc length travelled at time t, not clamped (sample() repeats a closed curve and extends an
  // open one straight beyond either end).
  double arc_length(double t_s) const;
  double speed(double t_s) const;

 private:
  struct Point {
    double x, y, heading, curvature;
  };
  Point at(double s) const;

  std::vector<double> s_;
  std::vector<Point> points_;
  SpeedProfile speed_;
  std::vector<double> knot_s_;  // arc length at each speed knot
  bool periodic_ = false;       // closed curves (circle, lemniscate) repeat
};

}  // namespace echelon::control
