// Tests for omni_core/limits.hpp: direction-keeping wheel-speed saturation and
// the twist limiter, which scales (vx, vy, wz) by one common factor so that a
// limited command keeps its direction (and the path its curvature).
//
// Base used for the wheel tests: the paper's X base with R = 0.05 m and
// d = 0.25 m, w_i = (sin a_i vx + cos a_i vy + d wz) / R, a = 45, 135, 225,
// 315 deg (wheel 1 FR, 2 RR, 3 RL, 4 FL).
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_core/angles.hpp"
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

// Stop command from (1.0, -0.5, 0): vx alone would need 0.5 s, vy 0.25 s; one
// common factor makes vx set the pace (0.02 m/s per step) and vy follow at
// half of it (0.01 m/s per step), so both reach zero at step 50 on the line.
TEST(TwistLimiter, DecelerationIsLimitedTooAndStaysOnTheLine) {
  TwistLimiter lim(limits(2.0, 2.0, 6.0));
  lim.reset(Twist2{1.0, -0.5, 0.0});
  for (int k = 1; k <= 50; ++k) {
    const Twist2 out = lim.limit(Twist2{}, kDt);
    ASSERT_NEAR(out.vx_m_s, 1.0 - 0.02 * k, 1e-12) << k;
    ASSERT_NEAR(out.vy_m_s, -0.5 + 0.01 * k, 1e-12) << k;
  }
  EXPECT_EQ(lim.last().vx_m_s, 0.0);
  EXPECT_EQ(lim.last().vy_m_s, 0.0);
}

// (5, -5, -10) into (1, 1, 3): factors 1/5, 1/5, 3/10; the smallest, 0.2, for
// all three: (1, -1, -2). Per-axis clipping would give (1, -1, -3).
TEST(TwistLimiter, VelocityIsScaledByOneFactorAndSymmetric) {
  TwistLimiter lim(limits(kInf, kInf, kInf));  // accel limits disabled
  Twist2 out = lim.limit(Twist2{5.0, -5.0, -10.0}, kDt);
  EXPECT_NEAR(out.vx_m_s, 1.0, 1e-15);
  EXPECT_NEAR(out.vy_m_s, -1.0, 1e-15);
  EXPECT_NEAR(out.wz_rad_s, -2.0, 1e-15);
  // Within limits: passed through (up to the rounding of prev + (cmd - prev)).
  out = lim.limit(Twist2{-0.4, 0.7, 2.5}, kDt);
  EXPECT_NEAR(out.vx_m_s, -0.4, 1e-15);
  EXPECT_NEAR(out.vy_m_s, 0.7, 1e-15);
  EXPECT_NEAR(out.wz_rad_s, 2.5, 1e-15);
}

// Different accel limits on each axis: on their own vx (1 m/s at 2 m/s^2)
// would take 0.5 s, vy (-1 m/s at 1 m/s^2) 1.0 s, wz (3 rad/s at 6 rad/s^2)
// 0.5 s. With one factor the slowest axis, vy, sets the pace: per step
// (0.01, -0.01, 0.03), all three arriving together after 1.0 s.
TEST(TwistLimiter, SlowestAxisSetsThePaceAndAllArriveTogether) {
  TwistLimiter lim(limits(2.0, 1.0, 6.0));
  for (int k = 1; k <= 100; ++k) {
    const Twist2 out = lim.limit(Twist2{1.0, -1.0, 3.0}, kDt);
    const double t = k * kDt;
    ASSERT_NEAR(out.vx_m_s, 1.0 * t, 1e-9) << k;
    ASSERT_NEAR(out.vy_m_s, -1.0 * t, 1e-9) << k;
    ASSERT_NEAR(out.wz_rad_s, 3.0 * t, 1e-9) << k;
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
  // Towards zero by one factor: vx binds (0.02 of 1.0), vy and wz follow.
  EXPECT_NEAR(out.vx_m_s, 0.98, 1e-12);
  EXPECT_NEAR(out.vy_m_s, 0.49, 1e-12);
  EXPECT_NEAR(out.wz_rad_s, 0.98, 1e-12);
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
  TwistLimiter all_inf(limits(kInf, kInf, kInf));
  Twist2 out = all_inf.limit(Twist2{0.8, 0.8, -2.0}, kDt);
  EXPECT_EQ(out.vx_m_s, 0.8);
  EXPECT_EQ(out.vy_m_s, 0.8);
  EXPECT_EQ(out.wz_rad_s, -2.0);
  // One finite axis still binds all three: 0.02 / 0.8 = 0.025 of the change.
  TwistLimiter one_finite(limits(kInf, 2.0, kInf));
  out = one_finite.limit(Twist2{0.8, 0.8, -2.0}, kDt);
  EXPECT_NEAR(out.vx_m_s, 0.02, 1e-15);
  EXPECT_NEAR(out.vy_m_s, 0.02, 1e-15);
  EXPECT_NEAR(out.wz_rad_s, -0.05, 1e-15);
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

// ---------------------------------------------------------------------------
// Direction keeping: properties over seeded random commands and limits
// ---------------------------------------------------------------------------

/// |a x b| / (|a| |b|) over the three components: 0 when parallel. Together
/// with a non-negative dot product it says "same direction".
double misalignment(const Twist2& a, const Twist2& b) {
  const double cx = a.vy_m_s * b.wz_rad_s - a.wz_rad_s * b.vy_m_s;
  const double cy = a.wz_rad_s * b.vx_m_s - a.vx_m_s * b.wz_rad_s;
  const double cz = a.vx_m_s * b.vy_m_s - a.vy_m_s * b.vx_m_s;
  const double na = std::sqrt(a.vx_m_s * a.vx_m_s + a.vy_m_s * a.vy_m_s + a.wz_rad_s * a.wz_rad_s);
  const double nb = std::sqrt(b.vx_m_s * b.vx_m_s + b.vy_m_s * b.vy_m_s + b.wz_rad_s * b.wz_rad_s);
  if (na == 0.0 || nb == 0.0) return 0.0;
  return std::sqrt(cx * cx + cy * cy + cz * cz) / (na * nb);
}

double dot(const Twist2& a, const Twist2& b) {
  return a.vx_m_s * b.vx_m_s + a.vy_m_s * b.vy_m_s + a.wz_rad_s * b.wz_rad_s;
}

/// Within `bound` up to the rounding of k * v (a few ulps): 1e-12 relative.
bool within(double v, double bound) { return std::abs(v) <= bound * (1.0 + 1e-12); }

/// A random component: zero one time in five (an axis not commanded), else
/// +- 10^U(-3, 1).
double randomComponent(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(rng) < 0.2) return 0.0;
  const double mag = std::pow(10.0, -3.0 + 4.0 * u(rng));
  return u(rng) < 0.5 ? -mag : mag;
}

/// A random limit: 10^U(-2, 1), infinite one time in eight (an accel limit off).
double randomLimit(std::mt19937_64& rng, bool may_be_inf) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (may_be_inf && u(rng) < 0.125) return kInf;
  return std::pow(10.0, -2.0 + 3.0 * u(rng));
}

/// Steps of kDt a ramp by `change` needs at the limits' rates (the slowest
/// axis), plus two for rounding.
int stepsNeeded(const Twist2& change, const TwistLimits& l) {
  const double s = std::max({std::abs(change.vx_m_s) / (l.max_ax_m_s2 * kDt),
                             std::abs(change.vy_m_s) / (l.max_ay_m_s2 * kDt),
                             std::abs(change.wz_rad_s) / (l.max_alpha_rad_s2 * kDt)});
  return static_cast<int>(std::ceil(s)) + 2;
}

TwistLimits randomLimits(std::mt19937_64& rng) {
  TwistLimits l;
  l.max_vx_m_s = randomLimit(rng, false);
  l.max_vy_m_s = randomLimit(rng, false);
  l.max_wz_rad_s = randomLimit(rng, false);
  l.max_ax_m_s2 = randomLimit(rng, true);
  l.max_ay_m_s2 = randomLimit(rng, true);
  l.max_alpha_rad_s2 = randomLimit(rng, true);
  return l;
}

// The hand-derived case: (2.0, 1.0, 0) into 0.5 m/s per axis. Per-axis
// clipping gave (0.5, 0.5): 45 deg. One factor, min(0.5 / 2, 0.5 / 1) = 0.25:
// (0.5, 0.25, 0), atan2(0.25, 0.5) = atan(1/2) = 26.565 deg, as commanded.
TEST(TwistLimiterDirection, HandDerivedDiagonalKeepsItsAngle) {
  TwistLimits l = limits(kInf, kInf, kInf);
  l.max_vx_m_s = 0.5;
  l.max_vy_m_s = 0.5;
  TwistLimiter lim(l);
  const Twist2 out = lim.limit(Twist2{2.0, 1.0, 0.0}, kDt);
  EXPECT_DOUBLE_EQ(out.vx_m_s, 0.5);
  EXPECT_DOUBLE_EQ(out.vy_m_s, 0.25);
  EXPECT_EQ(out.wz_rad_s, 0.0);
  EXPECT_NEAR(omni::radToDeg(std::atan2(out.vy_m_s, out.vx_m_s)), 26.565, 1e-3);
}

// From rest under acceleration limits 1 m/s^2 on x and y: the first step is
// (0.01, 0.005), i.e. the commanded 26.57 deg, not the 45 deg of (0.01, 0.01).
TEST(TwistLimiterDirection, HandDerivedStartFromRestKeepsItsAngle) {
  TwistLimiter lim(limits(1.0, 1.0, kInf));
  const Twist2 out = lim.limit(Twist2{0.8, 0.4, 0.0}, kDt);
  EXPECT_NEAR(out.vx_m_s, 0.01, 1e-15);
  EXPECT_NEAR(out.vy_m_s, 0.005, 1e-15);
}

// Any finite command and any limit set, from rest: the output is parallel to
// the command (same direction in (vx, vy, wz)), no longer than it, and within
// every velocity limit and every per-step change limit.
TEST(TwistLimiterDirection, OutputFromRestIsParallelAndWithinEveryLimit) {
  std::mt19937_64 rng(20261222);
  for (int trial = 0; trial < 20000; ++trial) {
    const TwistLimits l = randomLimits(rng);
    const Twist2 cmd{randomComponent(rng), randomComponent(rng), randomComponent(rng)};
    TwistLimiter lim(l);
    const Twist2 out = lim.limit(cmd, kDt);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    ASSERT_LE(misalignment(out, cmd), 1e-12);
    ASSERT_GE(dot(out, cmd), 0.0);
    ASSERT_LE(dot(out, out), dot(cmd, cmd) * (1.0 + 1e-12));
    ASSERT_TRUE(within(out.vx_m_s, l.max_vx_m_s));
    ASSERT_TRUE(within(out.vy_m_s, l.max_vy_m_s));
    ASSERT_TRUE(within(out.wz_rad_s, l.max_wz_rad_s));
    ASSERT_TRUE(within(out.vx_m_s, l.max_ax_m_s2 * kDt));
    ASSERT_TRUE(within(out.vy_m_s, l.max_ay_m_s2 * kDt));
    ASSERT_TRUE(within(out.wz_rad_s, l.max_alpha_rad_s2 * kDt));
  }
}

// A ramp from rest to a held command keeps vy / vx and wz / vx (the direction)
// at every step, never changes an axis by more than its limit * dt, and ends
// on the command scaled into the velocity limits.
TEST(TwistLimiterDirection, RampFromRestKeepsTheRatiosAtEveryStep) {
  std::mt19937_64 rng(7);
  int ramps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const TwistLimits l = randomLimits(rng);
    const Twist2 cmd{randomComponent(rng), randomComponent(rng), randomComponent(rng)};
    const Twist2 goal = omni::scaleIntoBox(cmd, l.max_vx_m_s, l.max_vy_m_s, l.max_wz_rad_s);
    TwistLimiter lim(l);
    Twist2 prev{};
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    const int steps = stepsNeeded(goal, l);
    if (steps > 100000) continue;  // a ramp of > 1000 s: not worth the time
    ++ramps;
    for (int k = 0; k < steps; ++k) {
      const Twist2 out = lim.limit(cmd, kDt);
      ASSERT_LE(misalignment(out, cmd), 1e-12) << "step " << k;
      ASSERT_GE(dot(out, cmd), 0.0) << "step " << k;
      if (cmd.vx_m_s != 0.0) {
        ASSERT_NEAR(out.vy_m_s / out.vx_m_s, cmd.vy_m_s / cmd.vx_m_s,
                    1e-12 * std::abs(cmd.vy_m_s / cmd.vx_m_s))
            << "step " << k;
        ASSERT_NEAR(out.wz_rad_s / out.vx_m_s, cmd.wz_rad_s / cmd.vx_m_s,
                    1e-12 * std::abs(cmd.wz_rad_s / cmd.vx_m_s))
            << "step " << k;
      }
      ASSERT_TRUE(within(out.vx_m_s - prev.vx_m_s, l.max_ax_m_s2 * kDt)) << "step " << k;
      ASSERT_TRUE(within(out.vy_m_s - prev.vy_m_s, l.max_ay_m_s2 * kDt)) << "step " << k;
      ASSERT_TRUE(within(out.wz_rad_s - prev.wz_rad_s, l.max_alpha_rad_s2 * kDt)) << "step " << k;
      prev = out;
    }
    EXPECT_NEAR(prev.vx_m_s, goal.vx_m_s, 1e-9 * (1.0 + std::abs(goal.vx_m_s)));
    EXPECT_NEAR(prev.vy_m_s, goal.vy_m_s, 1e-9 * (1.0 + std::abs(goal.vy_m_s)));
    EXPECT_NEAR(prev.wz_rad_s, goal.wz_rad_s, 1e-9 * (1.0 + std::abs(goal.wz_rad_s)));
  }
  EXPECT_GT(ramps, 250);  // most trials ramp to the end
}

// A stop (command zero) from any twist shrinks it along its own direction and
// reaches exactly zero.
TEST(TwistLimiterDirection, StopRampStaysOnTheLineAndEndsAtZero) {
  std::mt19937_64 rng(11);
  int stops = 0;
  for (int trial = 0; trial < 300; ++trial) {
    TwistLimits l = randomLimits(rng);
    l.max_vx_m_s = l.max_vy_m_s = l.max_wz_rad_s = kInf;  // start anywhere
    const Twist2 start{randomComponent(rng), randomComponent(rng), randomComponent(rng)};
    TwistLimiter lim(l);
    lim.reset(start);
    Twist2 out = start;
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    const int steps = stepsNeeded(start, l);
    if (steps > 100000) continue;  // a ramp of > 1000 s: not worth the time
    ++stops;
    for (int k = 0; k < steps && dot(out, out) > 0.0; ++k) {
      out = lim.limit(Twist2{}, kDt);
      ASSERT_LE(misalignment(out, start), 1e-12) << "step " << k;
      ASSERT_GE(dot(out, start), 0.0) << "step " << k;
    }
    EXPECT_EQ(out.vx_m_s, 0.0);
    EXPECT_EQ(out.vy_m_s, 0.0);
    EXPECT_EQ(out.wz_rad_s, 0.0);
  }
  EXPECT_GT(stops, 250);  // most trials stop within the steps allowed
}

// Within the box the twist is returned bit for bit (the default runs, whose
// commands stay within the limits, are unchanged).
TEST(ScaleIntoBox, WithinIsUntouchedAndInfiniteBoundsNeverBind) {
  const Twist2 t{0.3, -0.2, 1.0};
  const Twist2 a = omni::scaleIntoBox(t, 0.3, 0.2, 1.0);  // on the bounds: not scaled
  EXPECT_EQ(a.vx_m_s, 0.3);
  EXPECT_EQ(a.vy_m_s, -0.2);
  EXPECT_EQ(a.wz_rad_s, 1.0);
  const Twist2 b = omni::scaleIntoBox(Twist2{1e300, 0.0, -1e300}, kInf, 0.0, kInf);
  EXPECT_EQ(b.vx_m_s, 1e300);
  EXPECT_EQ(b.vy_m_s, 0.0);  // a zero component under a zero bound: no 0 / 0
  EXPECT_EQ(b.wz_rad_s, -1e300);
  const Twist2 c = omni::scaleIntoBox(Twist2{0.0, 0.0, 4.0}, 0.1, 0.1, 1.0);
  EXPECT_EQ(c.vx_m_s, 0.0);
  EXPECT_EQ(c.vy_m_s, 0.0);
  EXPECT_EQ(c.wz_rad_s, 1.0);
}

}  // namespace
