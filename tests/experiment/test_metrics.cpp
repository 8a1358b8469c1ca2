// The experiment's metrics over a run's rows: the closest approach between outlines.
#include <gtest/gtest.h>

#include "echelon/experiment/run.hpp"

namespace echelon::experiment {
namespace {

const formation::Footprint kTable1{2.0, 1.5};  // 2 m long, 1.5 m wide, centred on the axle midpoint

TEST(SmallestClearance, FindsTheTickAndThePair) {
  // Robot 2 drives past robot 1, closest abeam at t = 0.5 s (0.5 m gap); robot 3 stays away.
  std::vector<TrajectoryRow> rows;
  for (std::uint64_t k = 0; k <= 10; ++k) {
    const double t = 0.1 * static_cast<double>(k);
    rows.push_back({k, t, 1, 0, 0, 0});
    rows.push_back({k, t, 2, -5.0 + 10.0 * t, 2.0 + (t - 0.5) * (t - 0.5), 0});
    rows.push_back({k, t, 3, 50, 50, 0});
  }
  const Closest c = smallest_clearance(rows, kTable1);
  EXPECT_NEAR(c.distance_m, 0.5, 1e-12);
  EXPECT_NEAR(c.t_s, 0.5, 1e-12);
  EXPECT_EQ(c.a, 1u);
  EXPECT_EQ(c.b, 2u);
  EXPECT_NEAR(closest_approach(rows).distance_m, 2.0, 1e-12);
}

}  // namespace
}  // namespace echelon::experiment
