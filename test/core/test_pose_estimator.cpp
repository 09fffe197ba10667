// pose_estimator.hpp: the project's estimator against analytic arcs, with the
// gyro, its standstill bias estimate and an absolute heading.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/odometry_fixtures.hpp"
#include "omni_core/pose_estimator.hpp"

using namespace omni;

namespace {
constexpr double kDenc = 0.2, kDiam = 0.058, kCpr = 2000.0, kDt = 0.01;

PoseEstimatorConfig config(double gyro_weight) {
  PoseEstimatorConfig c;
  c.followers = presets::paperFollowerLayout(kDenc, kDiam, kCpr);
  c.follower_counter_bits = 16;
  c.gyro_weight = gyro_weight;
  c.gyro_bias.tau_s = 2.0;
  c.gyro_bias.settle_time_s = 0.5;
  return c;
}

/// Raw 16-bit counters from the synthesiser's increments.
struct RawCounters {
  std::array<std::uint32_t, 3> raw{65000, 100, 30000};
  void add(const std::array<std::int64_t, 3>& d) {
    for (int k = 0; k < 3; ++k) {
      raw[k] = static_cast<std::uint32_t>((static_cast<std::int64_t>(raw[k]) + d[k]) & 0xFFFF);
    }
  }
};
}  // namespace

TEST(PoseEstimator, ConstantTwistFollowsTheAnalyticArcAcrossCounterWrap) {
  // vx 0.25 m/s, vy -0.1 m/s, wz 0.4 rad/s for 20 s (1.27 turns); 16-bit counters wrap.
  PoseEstimator est(config(0.0));
  const FollowerOdometry model(config(0.0).followers);
  omni_test::FollowerCountSynth synth(model);
  RawCounters c;
  est.update(c.raw, NAN, std::nullopt, kDt);  // initialise the trackers
  const Twist2 tw{0.25, -0.1, 0.4};
  PoseEstimate e;
  for (int i = 0; i < 2000; ++i) {
    c.add(synth.step({tw.vx_m_s * kDt, tw.vy_m_s * kDt, tw.wz_rad_s * kDt}));
    e = est.update(c.raw, NAN, std::nullopt, kDt);
  }
  const Pose2 truth = expBodyDelta({tw.vx_m_s * 20.0, tw.vy_m_s * 20.0, tw.wz_rad_s * 20.0});
  EXPECT_NEAR(e.pose.x_m, truth.x_m, 5e-4);
  EXPECT_NEAR(e.pose.y_m, truth.y_m, 5e-4);
  EXPECT_NEAR(angleDifference(e.pose.yaw_rad, truth.yaw_rad), 0.0, 1e-3);
  EXPECT_NEAR(e.cos_yaw, std::cos(e.pose.yaw_rad), 1e-13);
  EXPECT_NEAR(e.sin_yaw, std::sin(e.pose.yaw_rad), 1e-13);
  EXPECT_NEAR(e.twist.vx_m_s, 0.25, 0.02);  // one step, quantised: 1 count = 9 mm/s
}

TEST(PoseEstimator, IncrementalHeadingTrigStaysConsistentOverLongRuns) {
  // cos/sin of the heading are propagated by small rotations between libm
  // re-syncs; over 200000 steps (33 min at 100 Hz, 64 turns) they must stay
  // within 1e-13 of cos/sin(yaw) and of unit length.
  PoseEstimator est(config(0.0));
  const FollowerOdometry model(config(0.0).followers);
  omni_test::FollowerCountSynth synth(model);
  RawCounters c;
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    c.add(synth.step({0.002, 0.001, 0.02 + 0.01 * std::sin(i * 1e-3)}));
    const PoseEstimate e = est.update(c.raw, NAN, std::nullopt, kDt);
    worst = std::max({worst, std::abs(e.cos_yaw - std::cos(e.pose.yaw_rad)),
                      std::abs(e.sin_yaw - std::sin(e.pose.yaw_rad))});
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(PoseEstimator, GyroBiasLearntAtStandstillIsRemovedWhileTurning) {
  // Gyro with a 0.5 deg/s bias. Stand still 5 s (bias learnt), then turn at
  // 0.5 rad/s for 6 s on the gyro alone. Without the estimate the heading
  // would be off by 0.5 * 6 = 3 deg; with it, by far less.
  PoseEstimator est(config(1.0));
  const FollowerOdometry model(config(1.0).followers);
  omni_test::FollowerCountSynth synth(model);
  RawCounters c;
  const double bias = degToRad(0.5);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (int i = 0; i < 500; ++i) est.update(c.raw, bias + noise(rng), std::nullopt, kDt);
  ASSERT_TRUE(est.gyroBias().valid);
  EXPECT_NEAR(est.gyroBias().bias_rad_s, bias, 1e-3);
  double truth_yaw = 0.0;
  for (int i = 0; i < 600; ++i) {
    c.add(synth.step({0.0, 0.0, 0.5 * kDt}));
    truth_yaw += 0.5 * kDt;
    est.update(c.raw, 0.5 + bias + noise(rng), std::nullopt, kDt);
  }
  EXPECT_NEAR(radToDeg(angleDifference(est.pose().yaw_rad, truth_yaw)), 0.0, 0.1);
}

TEST(PoseEstimator, AbsoluteHeadingPullsWithItsTimeConstant) {
  // Start 10 deg off; with absolute heading 0 and tau = 1 s the error after
  // 1 s is about e^-1 of 10 deg (backward Euler: (1 + dt/tau)^-100 = 0.3697).
  PoseEstimatorConfig cfg = config(0.0);
  cfg.heading_time_constant_s = 1.0;
  PoseEstimator est(cfg);
  est.reset(Pose2{0.0, 0.0, degToRad(10.0)});
  RawCounters c;
  for (int i = 0; i < 100; ++i) est.update(c.raw, NAN, 0.0, kDt);
  EXPECT_NEAR(radToDeg(est.pose().yaw_rad), 10.0 * std::pow(1.0 + kDt, -100.0), 1e-9);
}

TEST(PoseEstimator, ResetPlacesThePoseWithoutAJump) {
  PoseEstimator est(config(0.0));
  RawCounters c;
  est.update(c.raw, NAN, std::nullopt, kDt);
  c.add({500, 500, 500});
  est.update(c.raw, NAN, std::nullopt, kDt);
  est.reset(Pose2{1.0, 2.0, 0.5});
  c.add({40000, 0, 0});  // the counters moved while we were not looking
  const PoseEstimate e = est.update(c.raw, NAN, std::nullopt, kDt);
  EXPECT_DOUBLE_EQ(e.pose.x_m, 1.0);
  EXPECT_DOUBLE_EQ(e.pose.y_m, 2.0);
  EXPECT_DOUBLE_EQ(e.pose.yaw_rad, 0.5);
}

TEST(PoseEstimator, ValidationNamesTheParameter) {
  PoseEstimatorConfig cfg = config(1.5);
  try {
    PoseEstimator est(cfg);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_weight"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 1]"), std::string::npos) << e.what();
  }
  cfg = config(0.0);
  cfg.follower_counter_bits = 40;
  EXPECT_THROW(PoseEstimator{cfg}, std::invalid_argument);
}
