#include "echelon/controllers/control_law.hpp"

namespace echelon::control {

LawCommand FollowerLaw::toward(const RobotMeasurement&, const VirtualFollower&,
                               const FormationOffset&, double, const TorquePair&) {
  // Not asked of a law that does not follow paths (follows_paths()); no torque if it is.
  return {{}, CommandStatus::kBrakingInvalidInput, 0.0};
}

namespace {

class FuzzyLaw final : public FollowerLaw {
 public:
  FuzzyLaw(const FollowerParams& params, FollowerRules rules) : c_(params, std::move(rules)) {}
  void reset() override { c_.reset(); }
  LawCommand follow(const RobotMeasurement& own, const RobotMeasurement& reference, double age_s,
                    const FormationOffset& offset, double dt_s) override {
    return out(c_.update(own, reference, age_s, offset, dt_s));
  }
  bool follows_paths() const override { return true; }
  LawCommand toward(const RobotMeasurement& own, const VirtualFollower& target,
                    const FormationOffset& offset, double dt_s,
                    const TorquePair& feedforward) override {
    return out(c_.update_toward(own, target, offset, dt_s, feedforward));
  }

 private:
  static LawCommand out(const FollowerCommand& cmd) {
    return {cmd.torque, cmd.status, cmd.diagnostics.plan.K};
  }
  FollowerController c_;
};

// The baselines command wheel speeds; the velocity loop makes torques of them.
LawCommand through_velocity_loop(const VelocityLoopParams& loop, const RobotMeasurement& own,
                                 const WheelSpeedPlan& plan) {
  return {velocity_loop(loop, own,
                        from_wheel_speeds(plan.wheels, loop.wheel_radius_m, loop.half_track_m)),
          plan.status, plan.plan.K};
}

class KinematicLaw final : public FollowerLaw {
 public:
  KinematicLaw(const KinematicParams& params, KinematicRules rules, const VelocityLoopParams& loop)
      : c_(params, std::move(rules)), loop_(loop) {}
  void reset() override { c_.reset(); }
  LawCommand follow(const RobotMeasurement& own, const RobotMeasurement& reference, double,
                    const FormationOffset& offset, double dt_s) override {
    return through_velocity_loop(loop_, own, c_.update(own, reference, offset, dt_s));
  }

 private:
  KinematicFuzzyFollower c_;
  VelocityLoopParams loop_;
};

class DesaiLaw final : public FollowerLaw {
 public:
  DesaiLaw(const DesaiParams& params, const VelocityLoopParams& loop) : c_(params), loop_(loop) {}
  void reset() override {}  // stateless
  LawCommand follow(const RobotMeasurement& own, const RobotMeasurement& reference, double,
                    const FormationOffset& offset, double) override {
    return through_velocity_loop(loop_, own, c_.update(own, reference, offset));
  }

 private:
  DesaiFollower c_;
  VelocityLoopParams loop_;
};

}  // namespace

std::unique_ptr<FollowerLaw> make_fuzzy_law(const FollowerParams& params, FollowerRules rules) {
  return std::make_unique<FuzzyLaw>(params, std::move(rules));
}

std::unique_ptr<FollowerLaw> make_kinematic_law(const KinematicParams& params, KinematicRules rules,
                                                const VelocityLoopParams& loop) {
  return std::make_unique<KinematicLaw>(params, std::move(rules), loop);
}

std::unique_ptr<FollowerLaw> make_desai_law(const DesaiParams& params,
                                            const VelocityLoopParams& loop) {
  return std::make_unique<DesaiLaw>(params, loop);
}

}  // namespace echelon::control
