#include "echelon/controllers/planner.hpp"

#include <cmath>

namespace echelon::control {

void expect_io(const fuzzy::SugenoSystem& fis, const std::string& file,
               std::initializer_list<const char*> inputs, const char* output) {
  std::vector<fuzzy::LoadProblem> problems;
  if (fis.input_count() != inputs.size())
    problems.push_back({file, 0, "expected " + std::to_string(inputs.size()) + " inputs"});
  std::size_t i = 0;
  for (const char* name : inputs) {
    if (i < fis.input_count() && fis.input_name(i) != name)
      problems.push_back({file, 0,
                          "input " + std::to_string(i + 1) + " must be '" + name + "', found '" +
                              fis.input_name(i) + "'"});
    ++i;
  }
  if (fis.output_count() != 1 || fis.output_name(0) != output)
    problems.push_back({file, 0, std::string("expected the single output '") + output + "'"});
  if (!problems.empty()) throw fuzzy::LoadError(problems);
}

fuzzy::SugenoSystem load_rules(const std::string& folder, const char* file,
                               std::initializer_list<const char*> inputs, const char* output) {
  const std::string path = folder + "/" + file;
  auto fis = fuzzy::SugenoSystem::load(path);
  expect_io(fis, path, inputs, output);
  return fis;
}

namespace {

VirtualFollower place(const RobotMeasurement& ref, double ox, double oy, double blend_speed) {
  const double c = std::cos(ref.heading_rad);
  const double s = std::sin(ref.heading_rad);
  // Velocity of the point rigidly attached to the reference robot, in its frame.
  const double vx = ref.speed_mps - ref.yaw_rate_radps * oy;
  const double vy = ref.yaw_rate_radps * ox;
  // A nonholonomic robot can sit on that point only with its axis along that velocity, forward
  // or backward: delta = atan(vy / vx), which fades to 0 as the point stops (|vx| << blend).
  const double num = vy * vx, den = vx * vx + blend_speed * blend_speed;
  const double delta = num == 0.0 ? 0.0 : std::atan2(num, den);  // den > 0
  const double norm = 1.0 / std::sqrt(num * num + den * den);
  const double cd = den * norm, sd = num * norm;
  return {ref.x_m + c * ox - s * oy, ref.y_m + s * ox + c * oy, ref.heading_rad + delta,
          vx * cd + vy * sd,         c * cd - s * sd,           s * cd + c * sd};
}

}  // namespace

VirtualFollower virtual_follower(const RobotMeasurement& ref, const FormationOffset& offset,
                                 double blend_speed) {
  return place(ref, offset.distance_m * std::cos(offset.angle_rad),
               offset.distance_m * std::sin(offset.angle_rad), blend_speed);
}

SlotPosition slot_position(const RobotMeasurement& ref, const FormationOffset& offset) {
  const double ox = offset.distance_m * std::cos(offset.angle_rad);
  const double oy = offset.distance_m * std::sin(offset.angle_rad);
  const double c = std::cos(ref.heading_rad), s = std::sin(ref.heading_rad);
  return {ref.x_m + c * ox - s * oy, ref.y_m + s * ox + c * oy};
}

HeadingPlanner::HeadingPlanner(const PlannerParams& params, fuzzy::SugenoSystem co_md,
                               fuzzy::SugenoSystem co_k)
    : params_(params), co_md_(std::move(co_md)), co_k_(std::move(co_k)) {}

void HeadingPlanner::reset() {
  dl_e_.reset();
  de_theta_.reset();
  primed_ = false;
  backward_ = false;
}

Plan HeadingPlanner::plan(const RobotMeasurement& own, const RobotMeasurement& ref,
                          const FormationOffset& offset, double dt) {
  if (!(offset == cached_offset_)) {
    cached_offset_ = offset;
    cached_cos_ = std::cos(offset.angle_rad);
    cached_sin_ = std::sin(offset.angle_rad);
  }
  return plan_toward(own,
                     place(ref, offset.distance_m * cached_cos_, offset.distance_m * cached_sin_,
                           params_.heading_blend_speed_mps),
                     offset, dt);
}

Plan HeadingPlanner::plan_toward(const RobotMeasurement& own, const VirtualFollower& vf,
                                 const FormationOffset& offset, double dt) {
  Plan g;
  g.x_d = vf.x_m;
  g.y_d = vf.y_m;
  g.theta_ref = vf.heading_rad;
  g.v_ref = vf.speed_mps;

  // Geometry, Eqs. (11)-(13) (alpha with atan2(y, x), docs/errata.md, erratum 5).
  const double dx = vf.x_m - own.x_m;
  const double dy = vf.y_m - own.y_m;
  g.K = std::sqrt(dx * dx + dy * dy);
  g.l_e = dx * std::cos(own.heading_rad) + dy * std::sin(own.heading_rad);
  // The bearing of the target seen from the virtual follower's heading, alpha - theta_ref.
  const double along_track = vf.cos_heading * dx + vf.sin_heading * dy;
  double bearing = std::atan2(vf.cos_heading * dy - vf.sin_heading * dx, along_track);
  g.alpha = wrap_angle(vf.heading_rad + bearing);

  // Two-stage heading planner, Eqs. (14)-(16), blended on the circle (docs/errata.md, erratum 6).
  const double v_r[] = {std::abs(vf.speed_mps)};
  g.co_md = co_md_.evaluate(v_r);
  if (params_.approach_backward) {
    // Approach the target backward when the robot has to travel backward to reach it: the
    // along-track velocity it needs is the virtual follower's speed plus the along-track
    // error taken up in backward_catch_up_s. Hysteresis keeps the plan from flipping.
    const double needed = vf.speed_mps + along_track / params_.backward_catch_up_s;
    if (needed < -params_.backward_hysteresis_mps) backward_ = true;
    if (needed > params_.backward_hysteresis_mps) backward_ = false;
    if (backward_) bearing = wrap_angle(bearing + M_PI);
  }
  const double phi_md1 = vf.heading_rad + (1.0 - g.co_md) * bearing;
  const double k_in[] = {g.K};
  g.co_k = co_k_.evaluate(k_in);
  g.phi_md = phi_md1 + g.co_k * wrap_angle(vf.heading_rad - phi_md1);
  g.e_theta = wrap_angle(g.phi_md - own.heading_rad);  // Eq. (17), wrapped

  // The rate of the heading error is taken on its smooth part, the virtual follower's heading
  // against the robot's: the planner's blend can step (alpha swings as the target passes
  // abeam), and a step read as a rate would kick the torque difference.
  const double smooth_error = wrap_angle(vf.heading_rad - own.heading_rad);
  const double tau = params_.derivative_time_constant_s;
  if (!primed_ || !(offset == last_offset_)) {
    // A new offset (a formation switch) moves the target at once: restart the differences
    // so the jump is not read as a velocity.
    dl_e_.reset();
    if (!primed_) de_theta_.reset();
    primed_ = true;
    last_offset_ = offset;
  } else {
    de_theta_.update_delta(wrap_angle(smooth_error - last_smooth_error_), dt, tau);
  }
  dl_e_.update(g.l_e, dt, tau);
  last_smooth_error_ = smooth_error;
  g.dl_e = dl_e_.rate();
  g.de_theta = de_theta_.rate();
  return g;
}

}  // namespace echelon::control
