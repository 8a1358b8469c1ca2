// The follower's filter on received reference data: exact on steady motion, quieter on noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "echelon/formation/reference_filter.hpp"

namespace echelon::formation {
namespace {

// A unicycle on a circle of radius v / w about (0, R): the exact state at time t.
control::RobotMeasurement on_circle(double t) {
  const double v = 0.5, w = 0.0625;  // the circle-column leader: 8 m at 0.5 m/s
  const double phi = w * t;
  return {v / w * std::sin(phi), v / w * (1.0 - std::cos(phi)), phi, v, w};
}

TEST(ReferenceFilter, FirstMeasurementPassesThrough) {
  ReferenceFilter f({});
  const auto m = on_circle(3.0);
  const auto e = f.update(m, 0.02);
  EXPECT_EQ(e.x_m, m.x_m);
  EXPECT_EQ(e.heading_rad, m.heading_rad);
}

TEST(ReferenceFilter, SteadyMotionIsPredictedExactlySoThereIsNoLag) {
  // The prediction integrates the arc at the estimate's speed and yaw rate: on a steady circle
  // every innovation is zero, whatever the gains.
  ReferenceFilter f({0.05, 0.05, 0.05});
  for (int k = 0; k <= 3000; ++k) {
    const auto m = on_circle(0.02 * k);
    const auto e = f.update(m, 0.02);
    ASSERT_NEAR(e.x_m, m.x_m, 1e-9) << k;
    ASSERT_NEAR(e.y_m, m.y_m, 1e-9) << k;
    ASSERT_NEAR(e.heading_rad, m.heading_rad, 1e-12) << k;
  }
}

TEST(ReferenceFilter, CutsMeasurementNoise) {
  // White noise of the noisy-leader scenario. An alpha filter with gain g on white noise leaves
  // sqrt(g / (2 - g)) of its standard deviation (0.33 for g = 0.2); the speed and heading
  // estimates add some of their own error to the prediction, so the bound is looser: half.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  ReferenceFilter f({});
  double raw_pos = 0, est_pos = 0, raw_head = 0, est_head = 0;
  int count = 0;
  for (int k = 0; k <= 5000; ++k) {
    const auto truth = on_circle(0.02 * k);
    auto m = truth;
    m.x_m += 0.05 * n(rng);
    m.y_m += 0.05 * n(rng);
    m.heading_rad += 0.02 * n(rng);
    m.speed_mps += 0.05 * n(rng);
    const auto e = f.update(m, 0.02);
    if (k < 500) continue;  // the start-up transient
    raw_pos += std::pow(m.x_m - truth.x_m, 2) + std::pow(m.y_m - truth.y_m, 2);
    est_pos += std::pow(e.x_m - truth.x_m, 2) + std::pow(e.y_m - truth.y_m, 2);
    raw_head += std::pow(m.heading_rad - truth.heading_rad, 2);
    est_head += std::pow(e.heading_rad - truth.heading_rad, 2);
    ++count;
  }
  std::printf("noise left: position %.3f, heading %.3f\n", std::sqrt(est_pos / raw_pos),
              std::sqrt(est_head / raw_head));
  EXPECT_LT(std::sqrt(est_pos / raw_pos), 0.5);
  EXPECT_LT(std::sqrt(est_head / raw_head), 0.5);
  EXPECT_GT(count, 4000);
}

}  // namespace
}  // namespace echelon::formation
