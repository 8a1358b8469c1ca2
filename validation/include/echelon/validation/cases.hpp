// The validation cases of the paper's Section 3 (Figs. 3-6) plus an unequal constant-torque
// case, and the comparison of two trajectories.
#pragma once

#include <string>
#include <vector>

#include "echelon/simulator/open_loop.hpp"

namespace echelon::validation {

struct ValidationCase {
  std::string name;         // file-name friendly
  std::string description;  // what the paper shows
  sim::OpenLoopInput input;
  double duration_s;
};

// fig3-arbitrary-torque, fig4-equal-speed, fig5-unequal-speed, fig6-equal-torque,
// unequal-torque.
std::vector<ValidationCase> paper_cases();

struct Deviation {
  double max_position_m = 0.0;  // axle midpoint p0
  double max_heading_rad = 0.0;
  double final_position_m = 0.0;
};

// Compares two trajectories sampled at the same instants (throws if they are not).
Deviation compare(const std::vector<sim::TrajectorySample>& a,
                  const std::vector<sim::TrajectorySample>& b);

}  // namespace echelon::validation
