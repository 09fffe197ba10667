// Tests for omni_core/position_controller.hpp.
//
// Plant: an ideal kinematic point. Each step the commanded body twist is held
// for dt and the pose is integrated exactly on SE(2) (integrateExact), so the
// only dynamics are the controller's own. With a P-only world-axis loop and a
// constant heading this gives, per axis, e[k+1] = (1 - kp dt) e[k] exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "omni_core/angles.hpp"
#include "omni_core/position_controller.hpp"
#include "omni_core/se2.hpp"

namespace {

using omni::degToRad;
using omni::Pose2;
using omni::PositionController;
using omni::PositionControllerConfig;
using omni::Twist2;
using omni::WorldVelocity;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.01;

Pose2 step(const Pose2& p, const Twist2& t, double dt = kDt, double gain = 1.0) {
  return omni::integrateExact(
      p, omni::BodyDelta{gain * t.vx_m_s * dt, gain * t.vy_m_s * dt, gain * t.wz_rad_s * dt});
}

omni::PidConfig pOnly(double kp) {
  omni::PidConfig c;
  c.gains = {kp, kInf, 0.0};
  c.output_min = -kInf;
  c.output_max = kInf;
  return c;
}

omni::TwistLimits unlimited() {
  omni::TwistLimits l;
  l.max_vx_m_s = l.max_vy_m_s = l.max_wz_rad_s = kInf;
  l.max_ax_m_s2 = l.max_ay_m_s2 = l.max_alpha_rad_s2 = kInf;
  return l;
}

/// P-only on every axis, no limits: the pure proportional law.
PositionControllerConfig pOnlyConfig(double kp_xy, double kp_yaw) {
  PositionControllerConfig c;
  c.x = pOnly(kp_xy);
  c.y = pOnly(kp_xy);
  c.yaw = pOnly(kp_yaw);
  c.limits = unlimited();
  return c;
}

/// The default PI gains, but no acceleration limit (so one step shows the law).
PositionControllerConfig defaultGainsNoRamp() {
  PositionControllerConfig c;
  c.limits.max_ax_m_s2 = c.limits.max_ay_m_s2 = c.limits.max_alpha_rad_s2 = kInf;
  return c;
}

// ---------------------------------------------------------------------------
// Feed-forward and frames
// ---------------------------------------------------------------------------

struct FrameCase {
  double yaw_deg;
  WorldVelocity ff;
  Twist2 body;  // expected, by hand
};

// With zero pose error the PIDs output 0 and the twist is the reference's
// world velocity rotated into the body: b = R(-yaw) w.
TEST(PositionController, ZeroErrorGivesFeedForwardInBodyFrame) {
  const double h = 0.2 * std::sqrt(2.0);
  const FrameCase cases[] = {
      {0.0, {0.2, 0.0, 0.0}, {0.2, 0.0, 0.0}},
      {90.0, {0.2, 0.0, 0.0}, {0.0, -0.2, 0.0}},    // facing +y, world +x is on the right
      {-90.0, {0.0, 0.2, 0.0}, {-0.2, 0.0, 0.0}},   // facing -y, world +y is behind
      {-180.0, {0.2, 0.0, 0.5}, {-0.2, 0.0, 0.5}},  // facing -x; yaw rate passes through
      {45.0, {0.2, 0.2, -0.3}, {h, 0.0, -0.3}},     // moving straight ahead
      {135.0, {0.2, 0.2, 0.0}, {0.0, -h, 0.0}},
  };
  for (const FrameCase& c : cases) {
    SCOPED_TRACE(::testing::Message() << "yaw " << c.yaw_deg << " deg");
    PositionController ctl(defaultGainsNoRamp());
    const Pose2 pose{0.7, -0.4, omni::wrapToPi(degToRad(c.yaw_deg))};
    const Twist2 out = ctl.update(pose, c.ff, pose, kDt);
    EXPECT_NEAR(out.vx_m_s, c.body.vx_m_s, 1e-12);
    EXPECT_NEAR(out.vy_m_s, c.body.vy_m_s, 1e-12);
    EXPECT_NEAR(out.wz_rad_s, c.body.wz_rad_s, 1e-12);
  }
}

// With the default acceleration limits (2 m/s^2) the feed-forward is reached
// after a ramp, not at once: 0.2 m/s takes 0.1 s = 10 steps.
TEST(PositionController, DefaultLimiterRampsTheFeedForward) {
  PositionController ctl(PositionControllerConfig{});
  const Pose2 pose{0.0, 0.0, degToRad(90.0)};
  const WorldVelocity ff{0.2, 0.0, 0.0};
  Twist2 out = ctl.update(pose, ff, pose, kDt);
  EXPECT_NEAR(out.vy_m_s, -0.02, 1e-12);
  for (int k = 2; k <= 10; ++k) out = ctl.update(pose, ff, pose, kDt);
  EXPECT_NEAR(out.vx_m_s, 0.0, 1e-12);
  EXPECT_NEAR(out.vy_m_s, -0.2, 1e-12);
}

// A world-frame position error is corrected along the world axis whatever the
// heading: at yaw 90 deg, a target 0.1 m along world +x is to the robot's
// right, so the P term commands body -y at kp * 0.1.
TEST(PositionController, WorldErrorIsRotatedIntoBody) {
  PositionController ctl(pOnlyConfig(2.0, 3.0));
  const Pose2 est{0.0, 0.0, degToRad(90.0)};
  const Pose2 ref{0.1, 0.0, degToRad(90.0)};
  const Twist2 out = ctl.update(ref, WorldVelocity{}, est, kDt);
  EXPECT_NEAR(out.vx_m_s, 0.0, 1e-12);
  EXPECT_NEAR(out.vy_m_s, -0.2, 1e-12);
  EXPECT_NEAR(out.wz_rad_s, 0.0, 1e-12);
}

// ---------------------------------------------------------------------------
// Closed loop on the kinematic point
// ---------------------------------------------------------------------------

// P-only, kp = 2 1/s, dt = 10 ms, heading held at 1 rad (not 0, so the world
// -> body rotation is exercised). Discretely e[k] = (1 - x)^k e0, x = kp dt,
// exactly. Against the continuous exp(-kp t):
//   0 <= exp(-k x) - (1 - x)^k <= k x e^{-k x} * x / (2 (1 - x)) <= x / (2 e (1 - x))
// (from -ln(1 - x) - x <= x^2 / (2 (1 - x)) and max_u u e^-u = 1/e), i.e.
// 0.00375 |e0| for x = 0.02. The same factor on both axes means the point
// moves on the straight line to the target.
TEST(PositionController, POnlyTranslationDecaysAsExpMinusKpT) {
  const double kp = 2.0;
  PositionController ctl(pOnlyConfig(kp, 3.0));
  const Pose2 ref{1.0, 2.0, 1.0};
  Pose2 pose{1.5, 1.7, 1.0};
  const double ex0 = ref.x_m - pose.x_m, ey0 = ref.y_m - pose.y_m;  // (-0.5, 0.3)
  const double e0 = std::hypot(ex0, ey0);
  const double x = kp * kDt;
  const double bound = x / (2.0 * std::exp(1.0) * (1.0 - x)) * e0;
  double max_dev = 0.0;
  for (int k = 1; k <= 300; ++k) {
    pose = step(pose, ctl.update(ref, WorldVelocity{}, pose, kDt));
    const double ex = ref.x_m - pose.x_m, ey = ref.y_m - pose.y_m;
    const double geometric = std::pow(1.0 - x, k);
    ASSERT_NEAR(ex, geometric * ex0, 1e-12) << k;
    ASSERT_NEAR(ey, geometric * ey0, 1e-12) << k;
    ASSERT_NEAR(pose.yaw_rad, 1.0, 1e-15) << k;
    // Cross-track from the start-target line: e x e0 / |e0|.
    ASSERT_NEAR((ex * ey0 - ey * ex0) / e0, 0.0, 1e-12) << k;
    const double continuous = std::exp(-kp * k * kDt) * e0;
    const double dev = continuous - std::hypot(ex, ey);
    ASSERT_GE(dev, -1e-12) << k;  // the discrete loop is never slower than exp(-kp t)
    ASSERT_LE(dev, bound) << k;
    max_dev = std::max(max_dev, dev);
  }
  // The bound is tight: the deviation peaks near t = 1 / kp at about x / (2e) |e0|.
  EXPECT_GT(max_dev, 0.9 * bound);
}

// Yaw error across +-180 deg: from 170 deg to -170 deg is +20 deg CCW, not
// -340 deg. The P-only yaw loop (kp = 3) must turn CCW through 180 and the
// error decay as (1 - 3 dt)^k.
TEST(PositionController, YawErrorAcrossPiTakesTheShortWayAndDecays) {
  const double kp = 3.0;
  PositionController ctl(pOnlyConfig(2.0, kp));
  const Pose2 ref{0.0, 0.0, degToRad(-170.0)};
  Pose2 pose{0.0, 0.0, degToRad(170.0)};
  const double e0 = degToRad(20.0);
  bool crossed = false;
  for (int k = 1; k <= 300; ++k) {
    const Twist2 out = ctl.update(ref, WorldVelocity{}, pose, kDt);
    ASSERT_GT(out.wz_rad_s, 0.0) << "turning the long way at step " << k;
    ASSERT_LE(out.wz_rad_s, kp * e0 + 1e-12) << k;
    ASSERT_NEAR(out.vx_m_s, 0.0, 1e-15);
    ASSERT_NEAR(out.vy_m_s, 0.0, 1e-15);
    pose = step(pose, out);
    if (pose.yaw_rad < 0.0) crossed = true;
    const double e = omni::angleDifference(ref.yaw_rad, pose.yaw_rad);
    ASSERT_NEAR(e, std::pow(1.0 - kp * kDt, k) * e0, 1e-12) << k;
  }
  EXPECT_TRUE(crossed);
  EXPECT_NEAR(pose.yaw_rad, ref.yaw_rad, 1e-4);
}

TEST(PositionController, YawErrorSignAtTheSeam) {
  PositionController a(pOnlyConfig(2.0, 3.0));
  const Twist2 ccw =
      a.update(Pose2{0, 0, degToRad(-179.0)}, WorldVelocity{}, Pose2{0, 0, degToRad(179.0)}, kDt);
  EXPECT_NEAR(ccw.wz_rad_s, 3.0 * degToRad(2.0), 1e-12);
  PositionController b(pOnlyConfig(2.0, 3.0));
  const Twist2 cw =
      b.update(Pose2{0, 0, degToRad(179.0)}, WorldVelocity{}, Pose2{0, 0, degToRad(-179.0)}, kDt);
  EXPECT_NEAR(cw.wz_rad_s, -3.0 * degToRad(2.0), 1e-12);
}

// Yaw PD with derivative time 0.5 s, spinning CCW at 0.5 rad/s through the
// +-180 deg seam with zero error. Derivative on measurement gives
// -kp * td * yaw_rate = -1 * 0.5 * 0.5 = -0.25 rad/s every step; a derivative
// of the wrapped angle would add kp * td * 2 pi / dt = 314 rad/s at the seam.
// Limits are off so the limiter cannot hide a kick.
TEST(PositionController, NoDerivativeKickWhenTheHeadingWraps) {
  PositionControllerConfig cfg = pOnlyConfig(1.0, 1.0);
  cfg.yaw.gains.td_s = 0.5;
  PositionController ctl(cfg);
  const double rate = 0.5;
  bool crossed = false;
  double prev_yaw = 3.0;
  for (int k = 0; k < 100; ++k) {
    const double yaw = omni::wrapToPi(3.0 + rate * kDt * k);
    if (yaw < prev_yaw) crossed = true;
    prev_yaw = yaw;
    const Pose2 pose{0.0, 0.0, yaw};
    const Twist2 out = ctl.update(pose, WorldVelocity{}, pose, kDt);
    if (k == 0) {
      EXPECT_NEAR(out.wz_rad_s, 0.0, 1e-12);  // no history yet
    } else {
      ASSERT_NEAR(out.wz_rad_s, -1.0 * 0.5 * rate, 1e-9) << "step " << k << ", yaw " << yaw;
    }
  }
  EXPECT_TRUE(crossed);
}

// Combined pose error on the default PI gains: everything converges, and the
// path stays near the straight line although the heading turns on the way.
// Bound on the bend: during a step the body turns by wz dt, so the world
// displacement is rotated by at most |wz| dt / 2 from the commanded direction;
// summed over the path, the lateral offset is at most
// (dt / 2) max|wz| * path length <= 0.005 * 1.5 * 0.6 = 4.5 mm (no credit
// for the feedback, which pulls it back).
TEST(PositionController, CombinedErrorConvergesNearlyStraight) {
  PositionController ctl(pOnlyConfig(2.0, 3.0));
  const Pose2 ref{0.0, 0.0, 0.0};
  Pose2 pose{0.5, -0.3, 0.5};
  const double e0 = std::hypot(0.5, -0.3);
  double max_lateral = 0.0, path = 0.0, max_wz = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Twist2 out = ctl.update(ref, WorldVelocity{}, pose, kDt);
    max_wz = std::max(max_wz, std::abs(out.wz_rad_s));
    const Pose2 next = step(pose, out);
    path += std::hypot(next.x_m - pose.x_m, next.y_m - pose.y_m);
    pose = next;
    max_lateral = std::max(max_lateral, std::abs(pose.x_m * -0.3 - pose.y_m * 0.5) / e0);
  }
  EXPECT_LE(max_wz, 3.0 * 0.5 + 1e-12);
  EXPECT_LT(path, e0 * 1.01);
  EXPECT_LT(max_lateral, 0.5 * kDt * max_wz * path);
  EXPECT_NEAR(pose.x_m, 0.0, 1e-6);
  EXPECT_NEAR(pose.y_m, 0.0, 1e-6);
  EXPECT_NEAR(pose.yaw_rad, 0.0, 1e-6);
}

// A reference moving at 0.2 m/s with feed-forward, tracked by a plant that
// delivers only 80 % of the command. Steady state with P only:
//   0.8 (v + kp e) = v  ->  e = 0.25 v / kp = 0.25 * 0.2 / 2.5 = 0.02 m.
// The default PI (Ti = 4 s) removes it: closed loop s^2 + 0.8 kp s + 0.8 kp / Ti
// = s^2 + 2 s + 0.5, slowest pole -0.29 1/s, so after 40 s the error is below
// 0.02 * e^-11 ~ 3e-7 (checked at 1e-5).
TEST(PositionController, IntegralRemovesTrackingErrorOfAWeakPlant) {
  const double v = 0.2;
  auto run = [&](const PositionControllerConfig& cfg) {
    PositionController ctl(cfg);
    Pose2 pose{};
    double t = 0.0;
    for (int k = 0; k < 4000; ++k) {
      t += kDt;
      const Pose2 ref{v * t, 0.0, 0.0};
      pose = step(pose, ctl.update(ref, WorldVelocity{v, 0.0, 0.0}, pose, kDt), kDt, 0.8);
    }
    // Error as seen by the controller at the next call.
    return v * (t + kDt) - pose.x_m;
  };
  PositionControllerConfig p_only;
  p_only.x.gains.ti_s = kInf;
  EXPECT_NEAR(run(p_only), 0.02, 1e-6);
  EXPECT_NEAR(run(PositionControllerConfig{}), 0.0, 1e-5);
}

// Large error: the PID output saturates at 1 m/s and the body limiter ramps at
// 2 m/s^2, so vx goes 0.02, 0.04, ... and reaches 1 m/s after 50 steps.
TEST(PositionController, OutputIsVelocityAndAccelerationLimited) {
  PositionController ctl(PositionControllerConfig{});
  const Pose2 est{};
  const Pose2 ref{5.0, 0.0, 0.0};
  Twist2 out;
  for (int k = 1; k <= 60; ++k) {
    out = ctl.update(ref, WorldVelocity{}, est, kDt);
    ASSERT_NEAR(out.vx_m_s, std::min(1.0, 0.02 * k), 1e-9) << k;
  }
  EXPECT_NEAR(out.vx_m_s, 1.0, 1e-12);
  // Feed-forward on top of a saturated PID is still capped by the limiter.
  out = ctl.update(ref, WorldVelocity{0.5, 0.0, 0.0}, est, kDt);
  EXPECT_NEAR(out.vx_m_s, 1.0, 1e-12);
}

TEST(PositionController, ResetClearsIntegratorsAndLimiter) {
  PositionController ctl(defaultGainsNoRamp());
  const Pose2 est{};
  for (int k = 0; k < 100; ++k) ctl.update(Pose2{0.1, -0.1, 0.1}, WorldVelocity{}, est, kDt);
  // Without a reset the integrals keep pushing at zero error.
  const Twist2 wound = ctl.update(est, WorldVelocity{}, est, kDt);
  EXPECT_GT(std::abs(wound.vx_m_s), 1e-3);
  EXPECT_GT(std::abs(wound.vy_m_s), 1e-3);
  EXPECT_GT(std::abs(wound.wz_rad_s), 1e-3);
  ctl.reset();
  const Twist2 clean = ctl.update(est, WorldVelocity{}, est, kDt);
  EXPECT_EQ(clean.vx_m_s, 0.0);
  EXPECT_EQ(clean.vy_m_s, 0.0);
  EXPECT_EQ(clean.wz_rad_s, 0.0);
}

TEST(PositionController, BadTimeStepRepeatsThePreviousCommand) {
  PositionController ctl(pOnlyConfig(2.0, 3.0));
  const Pose2 est{};
  const Twist2 first = ctl.update(Pose2{0.1, 0.2, 0.3}, WorldVelocity{}, est, kDt);
  for (double dt : {0.0, -kDt, std::numeric_limits<double>::quiet_NaN()}) {
    const Twist2 out = ctl.update(Pose2{-1.0, -1.0, -1.0}, WorldVelocity{}, est, dt);
    EXPECT_EQ(out.vx_m_s, first.vx_m_s) << dt;
    EXPECT_EQ(out.vy_m_s, first.vy_m_s) << dt;
    EXPECT_EQ(out.wz_rad_s, first.wz_rad_s) << dt;
  }
}

}  // namespace
