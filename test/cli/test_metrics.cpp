// Cross-track error to the reference polyline, hand-derived.
#include <gtest/gtest.h>

#include <cmath>

#include "omni_cli/metrics.hpp"

using namespace omni;
using namespace omni::cli;

TEST(CrossTrack, NearestPointOnSegmentsAndCorners) {
  const std::vector<Pose2> square{{0, 0, 0}, {1.2, 0, 0}, {1.2, -1.2, 0}};
  // 3 cm left of the first side, mid-way: (0.6, 0.03) -> error (0, 0.03).
  CrossTrack c = crossTrack(square, 0.6, 0.03);
  EXPECT_NEAR(c.distance_m, 0.03, 1e-15);
  EXPECT_NEAR(c.ex_m, 0.0, 1e-15);
  EXPECT_NEAR(c.ey_m, 0.03, 1e-15);
  // Beyond the corner (1.23, 0.04): nearest point is the corner, error (0.03, 0.04) = 5 cm.
  c = crossTrack(square, 1.23, 0.04);
  EXPECT_NEAR(c.distance_m, 0.05, 1e-15);
  EXPECT_NEAR(c.ex_m, 0.03, 1e-15);
  // Inside the corner (1.18, -0.01): 1 cm from both sides.
  c = crossTrack(square, 1.18, -0.01);
  EXPECT_NEAR(c.distance_m, 0.01, 1e-12);
}

TEST(CrossTrack, DiagonalSegment) {
  const std::vector<Pose2> line{{0, 0, 0}, {1, 1, 0}};
  const CrossTrack c = crossTrack(line, 0.0, 0.2);  // distance 0.2 / sqrt(2)
  EXPECT_NEAR(c.distance_m, 0.2 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(c.ex_m, -0.1, 1e-15);
  EXPECT_NEAR(c.ey_m, 0.1, 1e-15);
}

TEST(TrackStatistics, MaxRmsComponentsAndDistance) {
  TrackStatistics s({{0, 0, 0}, {2, 0, 0}});
  s.add({0.0, 0.0, 0});
  s.add({1.0, 0.03, 0});
  s.add({2.0, -0.04, 0});
  EXPECT_NEAR(s.maxM(), 0.04, 1e-15);
  EXPECT_NEAR(s.maxAbsYM(), 0.04, 1e-15);
  EXPECT_NEAR(s.maxAbsXM(), 0.0, 1e-15);
  EXPECT_NEAR(s.rmsM(), std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 3.0), 1e-15);
  EXPECT_NEAR(s.distanceTravelledM(), std::hypot(1.0, 0.03) + std::hypot(1.0, 0.07), 1e-12);
}
