// The geometry and the two-stage fuzzy heading planner of the paper's Section 4 (Eqs. (11)-(17),
// Tables 2-3), shared by the dynamic follower and the kinematic baseline.
#pragma once

#include <string>

#include "echelon/controllers/fuzzy.hpp"
#include "echelon/controllers/types.hpp"

namespace echelon::control {

struct PlannerParams {
  double derivative_time_constant_s;  // dirty derivative of l_e and e_theta
  // Below this speed of the virtual follower its feasible heading fades to the reference
  // robot's heading (docs/controller-design.md, "the virtual follower").
  double heading_blend_speed_mps;
  // Take the bearing alpha modulo pi around the reference heading when the robot must travel
  // backward to reach its target, so it backs up instead of turning round. Off reproduces the
  // literal Eq. (14).
  bool approach_backward;
  // Backward means: the along-track speed needed to take up the along-track error within
  // backward_catch_up_s is below -backward_hysteresis_mps (forward again above +that; in
  // between the last choice holds, so the plan does not flip at every tick).
  double backward_catch_up_s;
  double backward_hysteresis_mps;

  // Its keys, beside the controller's own (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("derivative_time_constant_s", derivative_time_constant_s);
    f.positive("heading_blend_speed_mps", heading_blend_speed_mps);
    f.flag("approach_backward", approach_backward);
    f.positive("backward_catch_up_s", backward_catch_up_s);
    f.non_negative("backward_hysteresis_mps", backward_hysteresis_mps);
  }
};

// Where the virtual follower is and how it moves: offset (distance, angle) in the reference
// robot's frame, moved rigidly with the reference robot.
struct VirtualFollower {
  double x_m, y_m;
  double heading_rad;  // feasible heading for a nonholonomic robot at that point
  double speed_mps;    // signed along heading_rad
  double cos_heading, sin_heading;
};
VirtualFollower virtual_follower(const RobotMeasurement& reference, const FormationOffset& offset,
                                 double heading_blend_speed_mps);
// Its position alone, the same bits (the heading blend changes only its heading).
struct SlotPosition {
  double x_m, y_m;
};
SlotPosition slot_position(const RobotMeasurement& reference, const FormationOffset& offset);

struct Plan {
  double K = 0, alpha = 0, l_e = 0, dl_e = 0, e_theta = 0, de_theta = 0;
  double theta_ref = 0;  // heading of the virtual follower
  double phi_md = 0;     // planned heading, Eq. (16)
  double v_ref = 0;      // speed of the virtual follower
  double co_md = 0, co_k = 0;
  double x_d = 0, y_d = 0;  // virtual follower position
};

class HeadingPlanner {
 public:
  // co_md: v_r -> Co_md (Table 2); co_k: K -> Co_k (Table 3).
  HeadingPlanner(const PlannerParams& params, fuzzy::SugenoSystem co_md, fuzzy::SugenoSystem co_k);

  void reset();
  // Inputs must be finite and dt > 0 (the controllers check before calling).
  Plan plan(const RobotMeasurement& own, const RobotMeasurement& reference,
            const FormationOffset& offset, double dt);
  // The same toward a target given directly (a planned formation transition); `offset` is the
  // assignment's, only to tell a new assignment (which restarts the differences) from the same.
  Plan plan_toward(const RobotMeasurement& own, const VirtualFollower& target,
                   const FormationOffset& offset, double dt);

 private:
  PlannerParams params_;
  fuzzy::SugenoSystem co_md_, co_k_;
  DirtyDerivative dl_e_;
  DirtyDerivative de_theta_;  // fed wrapped increments of the smooth heading error
  bool primed_ = false;
  bool backward_ = false;  // approaching the target backward (with hysteresis)
  double last_smooth_error_ = 0.0;
  FormationOffset last_offset_{};
  FormationOffset cached_offset_{0.0, 0.0};  // and its cosine and sine
  double cached_cos_ = 1.0, cached_sin_ = 0.0;
};

// Checks that a rule base has exactly these inputs (in order) and this single output;
// fuzzy::LoadError otherwise.
void expect_io(const fuzzy::SugenoSystem& fis, const std::string& file,
               std::initializer_list<const char*> inputs, const char* output);
fuzzy::SugenoSystem load_rules(const std::string& folder, const char* file,
                               std::initializer_list<const char*> inputs, const char* output);

}  // namespace echelon::control
