// Tests for omni_core/heading_fusion.hpp: complementary heading filter,
// the paper's eq. (17) blends and the stationary gyro bias estimator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_core/angles.hpp"
#include "omni_core/heading_fusion.hpp"
#include "omni_core/paper/heading_blend.hpp"

namespace {

using omni::degToRad;
using omni::kPi;

// ---------------------------------------------------------- paper blend -----

TEST(PaperBlend, LiteralAveragesArithmetically) {
  EXPECT_DOUBLE_EQ(omni::paper::blendLiteral(degToRad(10.0), degToRad(30.0)), degToRad(20.0));
  // The eq. (17) trap: 179 and -179 deg average to 0 instead of 180.
  EXPECT_NEAR(omni::paper::blendLiteral(degToRad(179.0), degToRad(-179.0)), 0.0, 1e-15);
}

TEST(PaperBlend, WrapSafeBlendsOnTheCircle) {
  EXPECT_NEAR(omni::paper::blendWrapSafe(degToRad(10.0), degToRad(30.0)), degToRad(20.0), 1e-15);
  EXPECT_NEAR(std::abs(omni::paper::blendWrapSafe(degToRad(179.0), degToRad(-179.0))), kPi, 1e-12);
  EXPECT_NEAR(std::abs(omni::paper::blendWrapSafe(degToRad(-179.0), degToRad(179.0))), kPi, 1e-12);
  EXPECT_NEAR(omni::paper::blendWrapSafe(degToRad(170.0), degToRad(-176.0)), degToRad(177.0),
              1e-12);
}

// -------------------------------------------------- complementary filter ----

TEST(ComplementaryHeading, ValidatesTau) {
  EXPECT_THROW(omni::ComplementaryHeadingFilter(0.0), std::invalid_argument);
  EXPECT_THROW(omni::ComplementaryHeadingFilter(-1.0), std::invalid_argument);
  EXPECT_THROW(omni::ComplementaryHeadingFilter{std::numeric_limits<double>::infinity()},
               std::invalid_argument);
  try {
    omni::ComplementaryHeadingFilter f(-2.5);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tau_s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-2.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(0, inf)"), std::string::npos) << msg;
  }
  EXPECT_THROW(omni::ComplementaryHeadingFilter(
                   omni::ComplementaryHeadingConfig{1.0, std::numeric_limits<double>::quiet_NaN()}),
               std::invalid_argument);
}

TEST(ComplementaryHeading, OneStepHandComputed) {
  // tau = 0.9, dt = 0.1: alpha = 0.9, gain 0.1. yaw 0, delta 0.2, abs 1.2:
  // predicted 0.2, yaw = 0.2 + 0.1 * (1.2 - 0.2) = 0.3.
  omni::ComplementaryHeadingFilter f(0.9);
  EXPECT_DOUBLE_EQ(f.alpha(0.1), 0.9);
  EXPECT_NEAR(f.step(0.2, 0.1, 1.2), 0.3, 1e-15);
  // No absolute heading: pure integration.
  EXPECT_NEAR(f.step(-0.5, 0.1), -0.2, 1e-15);
}

TEST(ComplementaryHeading, ConvergesWithTimeConstant) {
  // Constant absolute heading, no motion. Per step the error shrinks by
  // alpha = 1/(1 + x), x = dt/tau, so after t = tau (n = tau/dt steps) the
  // ratio is (1 + x)^(-1/x). From x - x^2/2 <= ln(1 + x) <= x:
  //   e^-1 <= ratio <= e^(-1 + x/2),
  // i.e. relative to e^-1 the ratio is within x/2 (+O(x^2)).
  const double tau = 2.0;
  const double dt = 0.002;  // x = 1e-3
  const double x = dt / tau;
  const int n = static_cast<int>(std::lround(tau / dt));
  const double e0 = 1.0;  // rad, well inside (-pi, pi) so the wrap is inactive
  omni::ComplementaryHeadingFilter f(tau);
  const double target = 0.4;
  f.reset(target - e0);
  for (int k = 0; k < n; ++k) f.step(0.0, dt, target);
  const double ratio = (target - f.yaw_rad()) / e0;
  EXPECT_NEAR(ratio, std::pow(1.0 + x, -1.0 / x), 1e-12);  // exact discrete law
  EXPECT_GE(ratio, std::exp(-1.0) * (1.0 - 1e-12));
  EXPECT_LE(ratio, std::exp(-1.0 + x / 2.0));
  EXPECT_NEAR(ratio / std::exp(-1.0), 1.0, x / 2.0 + 1e-9);  // 5e-4 relative
  // After 5 tau the same argument gives e^-5 <= ratio <= e^(-5 + 5 x/2).
  for (int k = 0; k < 4 * n; ++k) f.step(0.0, dt, target);
  const double ratio5 = (target - f.yaw_rad()) / e0;
  EXPECT_GE(ratio5, std::exp(-5.0) * (1.0 - 1e-12));
  EXPECT_LE(ratio5, std::exp(-5.0 + 5.0 * x / 2.0));
}

TEST(ComplementaryHeading, RateBiasGivesSteadyErrorBiasTimesTau) {
  // Truth constant 0; the integrated rate has bias b: delta = b dt. Fixed
  // point e = alpha (e + b dt) -> e = b dt alpha / (1 - alpha) = b tau.
  const double tau = 0.5;
  const double dt = 0.01;
  const double b = 0.02;  // rad/s
  omni::ComplementaryHeadingFilter f(tau);
  for (int k = 0; k < 5000; ++k) f.step(b * dt, dt, 0.0);  // 100 tau
  EXPECT_NEAR(f.yaw_rad(), b * tau, 1e-12);
}

TEST(ComplementaryHeading, FollowsIntegratedRateAtHighFrequency) {
  // Truth: fast 5 Hz yaw oscillation, amplitude 0.5 rad. The rate path is
  // exact; the absolute heading is truth plus white noise (sigma 0.2 rad,
  // seeded). The absolute noise reaches the output through the low-pass
  // only: std ~ sigma * sqrt(dt / (2 tau)) = 0.2 * sqrt(0.005 / 6) ~ 5.8e-3.
  // Tolerance: RMS error < 1e-2 rad and max error < 3e-2 rad (~5 sigma),
  // versus the 0.5 rad oscillation and 0.2 rad input noise.
  const unsigned seed = 4242u;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.2);
  const double tau = 3.0;
  const double dt = 0.005;
  omni::ComplementaryHeadingFilter f(tau);
  auto truth = [](double t) { return 0.5 * std::sin(2.0 * kPi * 5.0 * t); };
  double sum_sq = 0.0;
  double worst = 0.0;
  const int n = 20000;  // 100 s
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    const double delta = truth(t) - truth(t - dt);
    f.step(delta, dt, truth(t) + noise(rng));
    const double err = omni::angleDifference(f.yaw_rad(), truth(t));
    sum_sq += err * err;
    worst = std::max(worst, std::abs(err));
  }
  EXPECT_LT(std::sqrt(sum_sq / n), 1e-2);
  EXPECT_LT(worst, 3e-2);
}

TEST(ComplementaryHeading, FollowsRateWhileAbsoluteHoldsStill) {
  // A quick 0.3 rad turn in 0.1 s while the absolute source still reports
  // the old heading (slow, lagging compass): the output follows the rate,
  // losing only about (1 - alpha) per step of the step's disagreement.
  const double tau = 2.0;
  const double dt = 0.01;
  omni::ComplementaryHeadingFilter f(tau);
  for (int k = 0; k < 10; ++k) f.step(0.03, dt, 0.0);
  // Upper bound of the lost fraction: 10 steps * gain (~0.005) each.
  EXPECT_GT(f.yaw_rad(), 0.3 * (1.0 - 10.0 * dt / (tau + dt)));
  EXPECT_LT(f.yaw_rad(), 0.3);
}

TEST(ComplementaryHeading, ContinuousAcrossPlusMinus180) {
  // Turning CCW from 175 to -175 deg (+10 deg) with a consistent absolute
  // heading that wraps from 179 to -179 in the middle: no jump.
  omni::ComplementaryHeadingFilter f(1.0);
  f.reset(degToRad(175.0));
  double prev = f.yaw_rad();
  for (int k = 1; k <= 100; ++k) {
    const double abs_yaw = omni::wrapToPi(degToRad(175.0 + 0.1 * k));
    const double y = f.step(degToRad(0.1), 0.01, abs_yaw);
    SCOPED_TRACE("step " + std::to_string(k));
    EXPECT_NEAR(omni::angleDifference(y, prev), degToRad(0.1), 1e-12);
    EXPECT_NEAR(omni::angleDifference(y, abs_yaw), 0.0, 1e-12);
    EXPECT_GE(y, -kPi);
    EXPECT_LT(y, kPi);
    prev = y;
  }
  EXPECT_NEAR(f.yaw_rad(), degToRad(-175.0), 1e-12);

  // Estimate at 179 deg, absolute fixed at -179 deg: converges through 180,
  // never through 0 (the literal eq. (17) would jump towards 0).
  omni::ComplementaryHeadingFilter g(0.5);
  g.reset(degToRad(179.0));
  double prev_g = g.yaw_rad();
  for (int k = 0; k < 1000; ++k) {
    const double y = g.step(0.0, 0.01, degToRad(-179.0));
    EXPECT_LT(std::abs(omni::angleDifference(y, prev_g)), degToRad(0.05));
    EXPECT_GT(std::abs(y), degToRad(178.9));
    prev_g = y;
  }
  EXPECT_NEAR(g.yaw_rad(), degToRad(-179.0), 1e-6);
}

TEST(ComplementaryHeading, RejectsBadRunTimeInput) {
  omni::ComplementaryHeadingFilter f(1.0);
  f.reset(0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(f.step(nan, 0.01, 0.0), 0.5);     // whole step rejected
  EXPECT_NEAR(f.step(0.1, 0.01, nan), 0.6, 1e-15);   // delta kept, no correction
  EXPECT_NEAR(f.step(0.1, -0.01, 0.0), 0.7, 1e-15);  // negative dt: no correction
  f.reset(nan);
  EXPECT_NEAR(f.yaw_rad(), 0.7, 1e-15);
  EXPECT_EQ(f.rejectedInputs(), 4u);
  // dt = 0: alpha = 1, the absolute heading has no weight.
  EXPECT_NEAR(f.step(0.0, 0.0, -1.0), 0.7, 1e-15);
}

// -------------------------------------------------------- gyro bias ---------

TEST(GyroBias, ValidatesParameters) {
  EXPECT_THROW(omni::GyroBiasEstimator(omni::GyroBiasConfig{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(omni::GyroBiasEstimator(omni::GyroBiasConfig{1.0, -0.1}), std::invalid_argument);
  try {
    omni::GyroBiasEstimator e(omni::GyroBiasConfig{5.0, -3.0});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("settle_time_s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0, inf)"), std::string::npos) << msg;
  }
}

TEST(GyroBias, RecoversBiasFromNoisyStationaryData) {
  // Gyro = bias 0.012 rad/s + white noise sigma 0.005 rad/s at 100 Hz, seeded.
  // EMA steady-state std = sigma * sqrt(w / (2 - w)) ~ sigma * sqrt(dt / (2 tau))
  // = 0.005 * sqrt(0.01 / 10) = 1.6e-4 rad/s. Tolerance 1e-3 rad/s (> 6 std).
  const unsigned seed = 777u;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.005);
  const double bias = 0.012;
  const double dt = 0.01;
  omni::GyroBiasEstimator est(omni::GyroBiasConfig{5.0, 1.0});
  // Settling: the robot just stopped, the body still rocks (large readings).
  for (int k = 0; k < 50; ++k) est.update(0.5, true, dt);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, 0.0);  // nothing used during settle
  EXPECT_FALSE(est.bias().valid);
  for (int k = 0; k < 50; ++k)
    est.update(bias + noise(rng), true, dt);  // rest of the 1 s (also ignored)
  omni::GyroBias b{};
  for (int k = 0; k < 3000; ++k) b = est.update(bias + noise(rng), true, dt);  // 30 s
  EXPECT_TRUE(b.valid);
  EXPECT_NEAR(b.bias_rad_s, bias, 1e-3);
  EXPECT_NEAR(est.corrected(bias), 0.0, 1e-3);
}

TEST(GyroBias, RunningMeanStartThenValidAfterTau) {
  // Noise-free constant input: the running-mean start gives the exact value
  // immediately (an EMA started at 0 would still be off by e^-t/tau).
  omni::GyroBiasEstimator est(omni::GyroBiasConfig{2.0, 0.0});
  omni::GyroBias b = est.update(-0.03, true, 0.01);
  EXPECT_NEAR(b.bias_rad_s, -0.03, 1e-15);
  EXPECT_FALSE(b.valid);
  EXPECT_DOUBLE_EQ(est.corrected(-0.03), -0.03);                    // not valid yet: unchanged
  for (int k = 0; k < 150; ++k) b = est.update(-0.03, true, 0.01);  // 1.51 s < tau
  EXPECT_FALSE(b.valid);
  for (int k = 0; k < 60; ++k) b = est.update(-0.03, true, 0.01);  // 2.11 s >= tau
  EXPECT_TRUE(b.valid);
  EXPECT_NEAR(b.bias_rad_s, -0.03, 1e-15);
}

TEST(GyroBias, ForgetsNothingWhileMovingAndResettles) {
  omni::GyroBiasEstimator est(omni::GyroBiasConfig{1.0, 0.5});
  for (int k = 0; k < 300; ++k) est.update(0.01, true, 0.01);
  const omni::GyroBias before = est.bias();
  ASSERT_TRUE(before.valid);
  // Moving: large true rates must not touch the estimate.
  for (int k = 0; k < 500; ++k) est.update(1.5 * std::sin(0.1 * k), false, 0.01);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, before.bias_rad_s);
  EXPECT_TRUE(est.bias().valid);
  EXPECT_DOUBLE_EQ(est.stationaryTime_s(), 0.0);
  // Stopped again: the first 0.5 s (settle) are ignored even if they rock.
  for (int k = 0; k < 40; ++k) est.update(0.8, true, 0.01);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, before.bias_rad_s);
  // After settling, a new bias (temperature drift) is tracked with tau.
  for (int k = 0; k < 10; ++k) est.update(0.01, true, 0.01);    // finish the settle window
  for (int k = 0; k < 1000; ++k) est.update(0.02, true, 0.01);  // 10 tau
  EXPECT_NEAR(est.bias().bias_rad_s, 0.02, 0.01 * std::exp(-9.0));
  // Bad samples are ignored and counted.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double held = est.bias().bias_rad_s;
  est.update(nan, true, 0.01);
  est.update(0.5, true, 0.0);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, held);
  EXPECT_EQ(est.rejectedSamples(), 2u);
  est.reset();
  EXPECT_FALSE(est.bias().valid);
}

// The moving tracker against a reference rate: a walking bias is followed
// with the first-order lag of moving_tau_s, only while turning slowly.
TEST(GyroBias, TracksAWalkingBiasWhileMovingAgainstTheReference) {
  omni::GyroBiasConfig cfg{1.0, 0.0};
  cfg.moving_tau_s = 10.0;
  cfg.moving_max_rate_rad_s = 0.02;
  omni::GyroBiasEstimator est(cfg);
  const double dt = 0.01;
  for (int k = 0; k < 200; ++k) est.update(0.001, true, dt);  // standstill: 0.001 rad/s
  ASSERT_TRUE(est.bias().valid);
  ASSERT_NEAR(est.bias().bias_rad_s, 0.001, 1e-12);
  // The bias steps to 0.002 while the robot drives straight (true rate 0):
  // after 3 tau the estimate is within e^-3 of the step (hand-derived EMA:
  // (1 - dt/(tau+dt))^n with n = 3000 -> 0.0498 of the step left).
  for (int k = 0; k < 3000; ++k) {
    est.update(0.002, false, dt);
    est.trackMoving(0.002, 0.0, dt);
  }
  const double left = std::pow(1.0 - dt / (10.0 + dt), 3000.0);
  EXPECT_NEAR(est.bias().bias_rad_s, 0.002 - 0.001 * left, 1e-12);
  EXPECT_EQ(est.movingUpdates(), 3000u);
  // Turning faster than the gate: nothing is learned, whatever the reference
  // says (a 1 % scale error at 0.5 rad/s would be 0.005 rad/s of false bias).
  const double held = est.bias().bias_rad_s;
  for (int k = 0; k < 500; ++k) est.trackMoving(0.5 + held, 0.495, dt);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, held);
  EXPECT_EQ(est.movingUpdates(), 3000u);
  // Non-finite inputs are ignored.
  est.trackMoving(std::numeric_limits<double>::quiet_NaN(), 0.0, dt);
  est.trackMoving(held, std::numeric_limits<double>::infinity(), dt);
  EXPECT_DOUBLE_EQ(est.bias().bias_rad_s, held);
}

TEST(GyroBias, MovingTrackerIsOffByDefaultAndBeforeTheStandstillEstimate) {
  omni::GyroBiasEstimator off(omni::GyroBiasConfig{1.0, 0.0});  // moving_tau_s = inf
  for (int k = 0; k < 200; ++k) off.update(0.001, true, 0.01);
  for (int k = 0; k < 1000; ++k) off.trackMoving(0.005, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(off.bias().bias_rad_s, 0.001);
  EXPECT_EQ(off.movingUpdates(), 0u);
  omni::GyroBiasConfig cfg{1.0, 0.0};
  cfg.moving_tau_s = 5.0;
  omni::GyroBiasEstimator early(cfg);  // no standstill yet: the gate has no bias to trust
  for (int k = 0; k < 1000; ++k) early.trackMoving(0.005, 0.0, 0.01);
  EXPECT_EQ(early.movingUpdates(), 0u);
  cfg.moving_tau_s = 0.0;
  EXPECT_THROW(omni::GyroBiasEstimator{cfg}, std::invalid_argument);
  cfg.moving_tau_s = 5.0;
  cfg.moving_max_rate_rad_s = -1.0;
  EXPECT_THROW(omni::GyroBiasEstimator{cfg}, std::invalid_argument);
}

// Seeded stress: bias random walk 5e-5 rad/s/sqrt(s) (the simulator's
// MPU-9250), white gyro noise, a noisy unbiased reference; over 10 minutes
// of straight driving the tracked bias stays within 4 sigma of the truth,
// where sigma^2 = q^2 tau / 2 (lag of the walk) + r^2 / (2 tau) (reference
// and gyro noise through the EMA); without tracking the error is the walk
// itself (q sqrt(600) = 1.2e-3 rad/s, 1 sigma; the bound is 1.4e-3).
TEST(GyroBias, MovingTrackerBoundsAWalkingBiasSeeded) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    const double dt = 0.01, q = 5e-5, r = 2e-3;  // r: rate noise density [rad/s/sqrt(Hz)]
    omni::GyroBiasConfig cfg{1.0, 0.0};
    cfg.moving_tau_s = 20.0;
    omni::GyroBiasEstimator est(cfg);
    double bias = 0.003;
    for (int k = 0; k < 200; ++k) est.update(bias, true, dt);
    double worst = 0.0;
    for (int k = 0; k < 60000; ++k) {
      bias += q * std::sqrt(dt) * unit(rng);
      const double gyro = bias + 1.7e-4 / std::sqrt(dt) * unit(rng);
      const double reference = r / std::sqrt(dt) * unit(rng);
      est.update(gyro, false, dt);
      est.trackMoving(gyro, reference, dt);
      if (k > 6000) worst = std::max(worst, std::abs(est.bias().bias_rad_s - bias));
    }
    const double sigma = std::sqrt(q * q * 20.0 / 2.0 + (r * r + 1.7e-4 * 1.7e-4) / 40.0);
    EXPECT_LT(worst, 4.0 * sigma);
  }
}

}  // namespace
