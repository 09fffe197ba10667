// follower_odometry.hpp: exact 3x3 solve, analytic arcs, off-centre rotation,
// arbitrary layouts and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "core/odometry_fixtures.hpp"
#include "omni_core/follower_odometry.hpp"
#include "omni_core/paper/odometry.hpp"

using namespace omni;

namespace {
constexpr double kDenc = 0.2;    // follower distance from the centre [m]
constexpr double kDiam = 0.058;  // follower wheel diameter [m]
constexpr double kCpr = 2000.0;  // 500 lines x 4
const FollowerLayout kPaperLayout = presets::paperFollowerLayout(kDenc, kDiam, kCpr);
}  // namespace

TEST(FollowerOdometry, PaperLayoutMeasurementRows) {
  // Hand-derived: s1 = dx + d dyaw, s2 = dy + d dyaw, s3 = -dy + d dyaw.
  const FollowerOdometry odo(kPaperLayout);
  const Eigen::Matrix3d& a = odo.measurementMatrix();
  Eigen::Matrix3d expected;
  expected << 1, 0, kDenc, 0, 1, kDenc, 0, -1, kDenc;
  EXPECT_TRUE(a.isApprox(expected, 1e-15)) << a;
  EXPECT_NEAR(odo.metresPerCount(0), kPi * kDiam / kCpr, 1e-18);  // eq. (12) with D, not R
}

TEST(FollowerOdometry, SpinInPlaceIsNotTranslation) {
  // Spin 90 deg in place: every follower rolls d * pi/2 = 0.31416 m.
  const FollowerOdometry odo(kPaperLayout);
  const double s = kDenc * kPi / 2.0;
  const BodyDelta d = odo.deltaFromDistances(Eigen::Vector3d(s, s, s));
  EXPECT_NEAR(d.dx_m, 0.0, 1e-15);
  EXPECT_NEAR(d.dy_m, 0.0, 1e-15);
  EXPECT_NEAR(d.dyaw_rad, kPi / 2.0, 1e-15);
  // The paper's eq. (13) would report 0.314 m of x travel for the same readings.
  paper::PaperOdometry paper(
      paper::PaperOdometryConfig{{kDiam, kDiam, kDiam}, {kCpr, kCpr, kCpr}, kDenc, true});
  const auto counts = static_cast<std::int64_t>(std::llround(s / (kPi * kDiam / kCpr)));
  const Pose2 p = paper.update({counts, counts, counts}, kPi / 2.0);
  EXPECT_GT(std::hypot(p.x_m, p.y_m), 0.3);
}

TEST(FollowerOdometry, ConstantTwistMatchesTheAnalyticArc) {
  // vx = 0.3 m/s, vy = 0.1 m/s, wz = 0.5 rad/s for 10 s, 100 Hz, quantised counts.
  // Analytic: pose(t) = exp(t * twist); centre of the circle at R(-vy, vx)/wz.
  const FollowerOdometry odo(kPaperLayout);
  omni_test::FollowerCountSynth synth(odo);
  const double vx = 0.3, vy = 0.1, wz = 0.5, dt = 0.01;
  Pose2 p{};
  for (int i = 0; i < 1000; ++i) {
    p = integrateExact(p, odo.deltaFromCounts(synth.step({vx * dt, vy * dt, wz * dt})));
  }
  const Pose2 truth = expBodyDelta(BodyDelta{vx * 10.0, vy * 10.0, wz * 10.0});
  // Quantisation: one count is 91 um of travel; the running floor keeps the
  // total within one count per encoder, i.e. about 0.1 mm and 0.5 mrad.
  EXPECT_NEAR(p.x_m, truth.x_m, 3e-4);
  EXPECT_NEAR(p.y_m, truth.y_m, 3e-4);
  EXPECT_NEAR(angleDifference(p.yaw_rad, truth.yaw_rad), 0.0, 1e-3);
}

TEST(FollowerOdometry, RandomLayoutsRecoverTheIncrement) {
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> pos(-0.3, 0.3), ang(-kPi, kPi), mv(-0.05, 0.05);
  int tested = 0;
  for (int layout = 0; layout < 200; ++layout) {
    FollowerLayout l{};
    for (auto& f : l) {
      const double a = ang(rng);
      f.position_m = {pos(rng), pos(rng)};
      f.rolling_direction = {std::cos(a), std::sin(a)};
    }
    std::unique_ptr<FollowerOdometry> odo;
    try {
      odo = std::make_unique<FollowerOdometry>(l);
    } catch (const std::invalid_argument&) {
      continue;  // near-singular random layout; rejection is tested below
    }
    ++tested;
    for (int i = 0; i < 20; ++i) {
      const BodyDelta d{mv(rng), mv(rng), 4.0 * mv(rng)};
      SCOPED_TRACE(testing::Message() << "seed 314 layout " << layout << " sample " << i);
      const BodyDelta back = odo->deltaFromDistances(odo->distancesFromDelta(d));
      ASSERT_NEAR(back.dx_m, d.dx_m, 1e-9);
      ASSERT_NEAR(back.dy_m, d.dy_m, 1e-9);
      ASSERT_NEAR(back.dyaw_rad, d.dyaw_rad, 1e-9);
    }
  }
  EXPECT_GT(tested, 150);
}

TEST(FollowerOdometry, SingularLayoutRejected) {
  // Three parallel followers on one line cannot see rotation apart from translation.
  FollowerLayout l = kPaperLayout;
  for (int k = 0; k < 3; ++k) {
    l[k].position_m = {0.1 * k, 0.0};
    l[k].rolling_direction = {0.0, 1.0};
  }
  try {
    FollowerOdometry odo(l);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'followers'"), std::string::npos) << e.what();
  }
}

TEST(FollowerOdometry, BadWheelDiameterNamesTheFollower) {
  FollowerLayout l = kPaperLayout;
  l[2].wheel_diameter_m = -0.05;
  try {
    FollowerOdometry odo(l);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("followers[2].wheel_diameter_m"), std::string::npos)
        << e.what();
  }
}
