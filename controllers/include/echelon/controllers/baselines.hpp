// The controllers the paper compares against, driving the same dynamic robot through the
// wheel-velocity loop of tracking.hpp.
//
// - KinematicFuzzyFollower: a RECONSTRUCTION of Amoozgar et al.'s kinematic fuzzy controller
//   (the paper's ref. [12], not available): the same geometric inputs and heading planner, wheel
//   angular velocities out (docs/controller-design.md, "baselines").
// - DesaiFollower: Desai, Ostrowski and Kumar's l-psi control, an input-output linearization of
//   the distance l and bearing psi from the leader to a point d ahead of the follower's axle.
#pragma once

#include <string>
#include <vector>

#include "echelon/controllers/planner.hpp"
#include "echelon/controllers/tracking.hpp"

namespace echelon::control {

struct KinematicRules {
  fuzzy::SugenoSystem co_md, co_k;  // shared with the dynamic follower
  fuzzy::SugenoSystem speed;        // l_e, dl_e -> speed_cmd (m/s)
  fuzzy::SugenoSystem turn;         // e_theta, de_theta -> yaw_rate_cmd (rad/s)
  static KinematicRules load(const std::string& folder);
};

struct KinematicParams {
  PlannerParams planner;  // approach_backward false in [12]'s spirit
  bool feedforward;       // add the virtual follower's speed and yaw rate
  double max_wheel_speed_radps;
  double wheel_radius_m;
  double half_track_m;
  std::vector<std::string> validate() const;
  // Its keys under `kinematic:` (the wheel geometry is the robot model's).
  template <class Fields>
  void fields(Fields& f) {
    planner.fields(f);
    f.flag("feedforward", feedforward);
    f.positive("max_wheel_speed_radps", max_wheel_speed_radps);
  }
};

struct WheelSpeedPlan {
  WheelSpeedCommand wheels;
  CommandStatus status = CommandStatus::kOk;
  Plan plan;
};

class KinematicFuzzyFollower {
 public:
  KinematicFuzzyFollower(const KinematicParams& params, KinematicRules rules);
  void reset() { planner_.reset(); }
  WheelSpeedPlan update(const RobotMeasurement& own, const RobotMeasurement& reference,
                        const FormationOffset& offset, double dt_s);

 private:
  KinematicParams params_;
  HeadingPlanner planner_;
  fuzzy::SugenoSystem speed_, turn_;
};

struct DesaiParams {
  double lookahead_m;              // d: the controlled point ahead of the follower's axle
  double heading_blend_speed_mps;  // as in PlannerParams
  double distance_gain_per_s;
  double bearing_gain_per_s;
  double max_wheel_speed_radps;
  double wheel_radius_m;
  double half_track_m;
  std::vector<std::string> validate() const;
  // Its keys under `desai:` (the wheel geometry is the robot model's).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("lookahead_m", lookahead_m);
    f.positive("heading_blend_speed_mps", heading_blend_speed_mps);
    f.positive("distance_gain_per_s", distance_gain_per_s);
    f.positive("bearing_gain_per_s", bearing_gain_per_s);
    f.positive("max_wheel_speed_radps", max_wheel_speed_radps);
  }
};

class DesaiFollower {
 public:
  explicit DesaiFollower(const DesaiParams& params);
  WheelSpeedPlan update(const RobotMeasurement& own, const RobotMeasurement& reference,
                        const FormationOffset& offset) const;

 private:
  DesaiParams params_;
};

// Wheel rates for (u, w), scaled down together when a wheel would exceed its limit (keeps the
// path curvature).
WheelSpeedCommand to_wheel_speeds(double speed_mps, double yaw_rate_radps, double wheel_radius_m,
                                  double half_track_m, double max_wheel_speed_radps);

}  // namespace echelon::control
