// A filter on the reference robot's state as a follower receives it (not in the paper): the
// last estimate is carried forward one control period along the unicycle motion it describes
// (an arc at its speed and yaw rate) and pulled toward the new measurement by fixed gains, an
// alpha-beta filter. In steady motion (constant speed and yaw rate) the prediction is exact, so
// the filter adds no lag; noise on the measurement is cut by about sqrt(gain / (2 - gain)).
#pragma once

#include "echelon/controllers/types.hpp"

namespace echelon::formation {

struct ReferenceFilterParams {
  double position_gain = 0.2;  // share of the position innovation taken per tick, (0, 1]
  double heading_gain = 0.2;
  double rate_gain = 0.1;  // speed and yaw rate
  // Its keys under `network.filter:` (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.fraction("position_gain", position_gain);
    f.fraction("heading_gain", heading_gain);
    f.fraction("rate_gain", rate_gain);
  }
};

class ReferenceFilter {
 public:
  explicit ReferenceFilter(ReferenceFilterParams params) : p_(params) {}
  // The estimate after measurement m, dt after the previous one; the first passes through.
  control::RobotMeasurement update(const control::RobotMeasurement& m, double dt);
  void reset() { primed_ = false; }

 private:
  ReferenceFilterParams p_;
  control::RobotMeasurement estimate_{};
  bool primed_ = false;
};

}  // namespace echelon::formation
