// Tests for omni_core/limits.hpp: direction-keeping wheel-speed saturation and
// the per-axis twist limiter.
//
// Base used for the wheel tests: the paper's X base with R = 0.05 m and
// d = 0.25 m, w_i = (sin a_i vx + cos a_i vy + d wz) / R, a = 45, 135, 225,
// 315 deg (wheel 1 FR, 2 RR, 3 RL, 4 FL).
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "omni_core/kinematics.hpp"
#include "omni_core/limits.hpp"
#include "omni_core/presets.hpp"

namespace {

using omni::OmniKinematics;
using omni::Twist2;
using omni::TwistLimiter;
using omni::TwistLimits;
using omni::WheelVector;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kR = 0.05;
constexpr double kD = 0.25;
constexpr double kDt = 0.01;

const OmniKinematics<4>& paperBase() {
  static const OmniKinematics<4> k(omni::presets::paperXBase(kR, kD));
  return k;
}

using omni_test::expectInvalid;

// ---------------------------------------------------------------------------
// saturateWheelSpeeds
// ---------------------------------------------------------------------------

// 0.9 m/s forward + 3 rad/s spin. By hand (s = sin 45 deg = 0.70711):
//   w1 = w2 = (0.9 s + 0.25 * 3) / 0.05 = (0.63640 + 0.75) * 20 = 27.728 rad/s
//   w3 = w4 = (-0.9 s + 0.75) / 0.05 = 2.2721 rad/s
// Peak 27.728 > 20, so every wheel is scaled by 20 / 27.728 = 0.721295 and the
// twist becomes 0.721295 * (0.9, 0, 3) = (0.649165, 0, 2.163884).
TEST(SaturateWheelSpeeds, ForwardPlusSpinKeepsDirectionAndPeakEqualsLimit) {
  const Twist2 cmd{0.9, 0.0, 3.0};
  WheelVector<4> w = paperBase().inverse(cmd);
  const double s = std::sqrt(0.5);
  const double w_hi = (0.9 * s + kD * 3.0) / kR;
  const double w_lo = (-0.9 * s + kD * 3.0) / kR;
  ASSERT_NEAR(w_hi, 27.728, 1e-3);
  EXPECT_NEAR(w(0), w_hi, 1e-12);
  EXPECT_NEAR(w(1), w_hi, 1e-12);
  EXPECT_NEAR(w(2), w_lo, 1e-12);
  EXPECT_NEAR(w(3), w_lo, 1e-12);

  const double factor = omni::saturateWheelSpeeds<4>(w, 20.0);
  EXPECT_NEAR(factor, 20.0 / w_hi, 1e-15);
  EXPECT_NEAR(factor, 0.721295, 1e-6);
  EXPECT_NEAR(w.cwiseAbs().maxCoeff(), 20.0, 1e-12);
  EXPECT_NEAR(w(0), 20.0, 1e-12);
  EXPECT_NEAR(w(2), w_lo * factor, 1e-12);

  // Through FK the saturated wheels give the same twist, only slower.
  const Twist2 out = paperBase().forward(w);
  EXPECT_NEAR(out.vx_m_s, 0.9 * factor, 1e-12);
  EXPECT_NEAR(out.vy_m_s, 0.0, 1e-12);
  EXPECT_NEAR(out.wz_rad_s, 3.0 * factor, 1e-12);
  EXPECT_NEAR(out.vx_m_s, 0.649165, 1e-6);
  EXPECT_NEAR(out.wz_rad_s, 2.163884, 1e-6);
  EXPECT_NEAR(out.wz_rad_s / out.vx_m_s, 3.0 / 0.9, 1e-12);  // vx : wz kept
}

// A diagonal move with spin in reverse: the sign of the peak wheel must not
// matter and all three ratios survive.
TEST(SaturateWheelSpeeds, ReverseDiagonalWithSpinKeepsAllRatios) {
  const Twist2 cmd{-0.8, 0.5, -2.0};
  WheelVector<4> w = paperBase().inverse(cmd);
  const double peak_before = w.cwiseAbs().maxCoeff();
  ASSERT_GT(peak_before, 15.0);
  const double factor = omni::saturateWheelSpeeds<4>(w, 15.0);
  EXPECT_NEAR(factor, 15.0 / peak_before, 1e-15);
  EXPECT_NEAR(w.cwiseAbs().maxCoeff(), 15.0, 1e-12);
  const Twist2 out = paperBase().forward(w);
  EXPECT_NEAR(out.vx_m_s, cmd.vx_m_s * factor, 1e-12);
  EXPECT_NEAR(out.vy_m_s, cmd.vy_m_s * factor, 1e-12);
  EXPECT_NEAR(out.wz_rad_s, cmd.wz_rad_s * factor, 1e-12);
  EXPECT_NEAR(out.vy_m_s / out.vx_m_s, 0.5 / -0.8, 1e-12);
  EXPECT_NEAR(out.wz_rad_s / out.vx_m_s, -2.0 / -0.8, 1e-12);
}

TEST(SaturateWheelSpeeds, WithinLimitIsUntouchedBitForBit) {
  // 0.3 m/s sideways: |w_i| = 0.3 * 0.70711 / 0.05 = 4.243 rad/s < 20.
  WheelVector<4> w = paperBase().inverse(Twist2{0.0, 0.3, 0.0});
  const WheelVector<4> before = w;
  EXPECT_EQ(omni::saturateWheelSpeeds<4>(w, 20.0), 1.0);
  EXPECT_EQ(w, before);
}

TEST(SaturateWheelSpeeds, PeakExactlyAtLimitIsNotScaled) {
  WheelVector<4> w(20.0, -20.0, 5.0, 0.0);
  EXPECT_EQ(omni::saturateWheelSpeeds<4>(w, 20.0), 1.0);
  EXPECT_EQ(w, WheelVector<4>(20.0, -20.0, 5.0, 0.0));
}

TEST(SaturateWheelSpeeds, NegativePeakIsScaledByItsMagnitude) {
  WheelVector<4> w(-40.0, 10.0, -5.0, 20.0);
  EXPECT_DOUBLE_EQ(omni::saturateWheelSpeeds<4>(w, 20.0), 0.5);
  EXPECT_EQ(w, WheelVector<4>(-20.0, 5.0, -2.5, 10.0));
}

TEST(SaturateWheelSpeeds, NonFiniteWheelZeroesEverything) {
  WheelVector<4> w(1.0, kNaN, 2.0, 3.0);
  EXPECT_EQ(omni::saturateWheelSpeeds<4>(w, 20.0), 0.0);
  EXPECT_EQ(w, WheelVector<4>::Zero());

  WheelVector<4> v(1.0, 2.0, -kInf, 3.0);
  EXPECT_EQ(omni::saturateWheelSpeeds<4>(v, 20.0), 0.0);
  EXPECT_EQ(v, WheelVector<4>::Zero());
}

// ---------------------------------------------------------------------------
// TwistLimiter
// ---------------------------------------------------------------------------

TwistLimits limits(double ax, double ay, double alpha) {
  TwistLimits l;
  l.max_vx_m_s = 1.0;
  l.max_vy_m_s = 1.0;
  l.max_wz_rad_s = 3.0;
  l.max_ax_m_s2 = ax;
  l.max_ay_m_s2 = ay;
  l.max_alpha_rad_s2 = alpha;
  return l;
}

// 0 -> 1 m/s at 2 m/s^2 takes 1 / 2 = 0.5 s, i.e. 50 steps of 10 ms, each
// adding 2 * 0.01 = 0.02 m/s.
TEST(TwistLimiter, RampsZeroToOneMetrePerSecondInExactlyHalfASecond) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  Twist2 out;
  for (int k = 1; k <= 50; ++k) {
    const double before = lim.last().vx_m_s;
    out = lim.limit(Twist2{1.0, 0.0, 0.0}, kDt);
    ASSERT_NEAR(out.vx_m_s, 0.02 * k, 1e-12) << "step " << k;
    ASSERT_NEAR(out.vx_m_s - before, 0.02, 1e-12) << "step " << k;
    if (k < 50) {
      ASSERT_LT(out.vx_m_s, 1.0 - 0.019) << "step " << k;
    }
  }
  EXPECT_NEAR(out.vx_m_s, 1.0, 1e-12);  // t = 50 * 0.01 = 0.5 s
  EXPECT_EQ(out.vy_m_s, 0.0);
  EXPECT_EQ(out.wz_rad_s, 0.0);
  // Once there it stays at the command (exactly, after at most one more step).
  out = lim.limit(Twist2{1.0, 0.0, 0.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 1.0);
  out = lim.limit(Twist2{1.0, 0.0, 0.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 1.0);
  EXPECT_EQ(lim.rejectedCommands(), 0);
}

TEST(TwistLimiter, DecelerationIsLimitedToo) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  lim.reset(Twist2{1.0, -0.5, 0.0});
  // Stop command: vx needs 0.5 s, vy 0.25 s.
  for (int k = 1; k <= 50; ++k) {
    const Twist2 out = lim.limit(Twist2{}, kDt);
    ASSERT_NEAR(out.vx_m_s, 1.0 - 0.02 * k, 1e-12) << k;
    ASSERT_NEAR(out.vy_m_s, k <= 25 ? -0.5 + 0.02 * k : 0.0, 1e-12) << k;
  }
}

TEST(TwistLimiter, VelocityIsClampedPerAxisAndSymmetric) {
  TwistLimiter lim(limits(kInf, kInf, kInf));  // accel limits disabled
  Twist2 out = lim.limit(Twist2{5.0, -5.0, -10.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 1.0);
  EXPECT_EQ(out.vy_m_s, -1.0);
  EXPECT_EQ(out.wz_rad_s, -3.0);
  // Within limits: passed through (up to the rounding of prev + (cmd - prev)).
  out = lim.limit(Twist2{-0.4, 0.7, 2.5}, kDt);
  EXPECT_NEAR(out.vx_m_s, -0.4, 1e-15);
  EXPECT_NEAR(out.vy_m_s, 0.7, 1e-15);
  EXPECT_NEAR(out.wz_rad_s, 2.5, 1e-15);
}

// Different accel limits on each axis: each axis ramps at its own rate and one
// axis reaching (or not reaching) its limit does not scale the others.
// vx: 1 m/s at 2 m/s^2 -> 0.5 s; vy: -1 m/s at 1 m/s^2 -> 1.0 s;
// wz: 3 rad/s at 6 rad/s^2 -> 0.5 s.
TEST(TwistLimiter, AxesAreIndependent) {
  TwistLimiter lim(limits(2.0, 1.0, 6.0));
  for (int k = 1; k <= 100; ++k) {
    const Twist2 out = lim.limit(Twist2{1.0, -1.0, 3.0}, kDt);
    const double t = k * kDt;
    ASSERT_NEAR(out.vx_m_s, std::min(1.0, 2.0 * t), 1e-9) << k;
    ASSERT_NEAR(out.vy_m_s, -std::min(1.0, 1.0 * t), 1e-9) << k;
    ASSERT_NEAR(out.wz_rad_s, std::min(3.0, 6.0 * t), 1e-9) << k;
  }
  // Changing only wz leaves vx, vy exactly where they were.
  const Twist2 out = lim.limit(Twist2{1.0, -1.0, 0.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 1.0);
  EXPECT_EQ(out.vy_m_s, -1.0);
  EXPECT_NEAR(out.wz_rad_s, 3.0 - 0.06, 1e-12);
}

TEST(TwistLimiter, NonFiniteCommandIsRejectedCountedAndRampsToZero) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  lim.reset(Twist2{1.0, 0.5, 1.0});
  Twist2 out = lim.limit(Twist2{kNaN, 0.5, 1.0}, kDt);  // one bad axis drops the whole command
  EXPECT_EQ(lim.rejectedCommands(), 1);
  EXPECT_NEAR(out.vx_m_s, 0.98, 1e-12);
  EXPECT_NEAR(out.vy_m_s, 0.48, 1e-12);
  EXPECT_NEAR(out.wz_rad_s, 0.94, 1e-12);
  out = lim.limit(Twist2{0.0, kInf, 0.0}, kDt);
  out = lim.limit(Twist2{0.0, 0.0, -kInf}, kDt);
  EXPECT_EQ(lim.rejectedCommands(), 3);
  EXPECT_NEAR(out.vx_m_s, 0.94, 1e-12);
  EXPECT_TRUE(std::isfinite(out.vx_m_s) && std::isfinite(out.vy_m_s) &&
              std::isfinite(out.wz_rad_s));
  // A finite command afterwards is accepted and not counted.
  out = lim.limit(Twist2{0.94, 0.0, 0.0}, kDt);
  EXPECT_EQ(lim.rejectedCommands(), 3);
  EXPECT_NEAR(out.vx_m_s, 0.94, 1e-12);
}

TEST(TwistLimiter, BadTimeStepReturnsPreviousOutputUnchanged) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  const Twist2 first = lim.limit(Twist2{1.0, 1.0, 1.0}, kDt);
  for (double dt : {0.0, -0.01, kNaN, kInf}) {
    const Twist2 out = lim.limit(Twist2{-1.0, -1.0, -1.0}, dt);
    EXPECT_EQ(out.vx_m_s, first.vx_m_s) << dt;
    EXPECT_EQ(out.vy_m_s, first.vy_m_s) << dt;
    EXPECT_EQ(out.wz_rad_s, first.wz_rad_s) << dt;
  }
  EXPECT_EQ(lim.rejectedCommands(), 0);  // bad dt is not a rejected command
}

TEST(TwistLimiter, InfiniteAccelerationDisablesTheRamp) {
  TwistLimiter lim(limits(kInf, 2.0, kInf));
  const Twist2 out = lim.limit(Twist2{0.8, 0.8, -2.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 0.8);
  EXPECT_NEAR(out.vy_m_s, 0.02, 1e-15);
  EXPECT_EQ(out.wz_rad_s, -2.0);
}

TEST(TwistLimiter, ResetSetsMemory) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  lim.reset(Twist2{0.5, 0.0, 0.0});
  EXPECT_NEAR(lim.limit(Twist2{1.0, 0.0, 0.0}, kDt).vx_m_s, 0.52, 1e-12);
  lim.reset();
  EXPECT_NEAR(lim.limit(Twist2{1.0, 0.0, 0.0}, kDt).vx_m_s, 0.02, 1e-12);
}

TEST(TwistLimiter, InvalidLimitsThrowNamingTheParameter) {
  auto with = [](auto mutate) {
    TwistLimits l;
    mutate(l);
    return l;
  };
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_vx_m_s = 0.0; })}; },
                "max_vx_m_s");
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_vy_m_s = -1.0; })}; },
                "max_vy_m_s");
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_wz_rad_s = kNaN; })}; },
                "max_wz_rad_s");
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_ax_m_s2 = 0.0; })}; },
                "max_ax_m_s2");
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_ay_m_s2 = kNaN; })}; },
                "max_ay_m_s2");
  expectInvalid([&] { TwistLimiter{with([](TwistLimits& l) { l.max_alpha_rad_s2 = -6.0; })}; },
                "max_alpha_rad_s2");
  EXPECT_NO_THROW(TwistLimiter{with([](TwistLimits& l) { l.max_vx_m_s = kInf; })});
}

}  // namespace
