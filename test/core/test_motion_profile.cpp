// Tests for omni_core/motion_profile.hpp: rest-to-rest trapezoidal and
// triangular profiles, with phase times and peak velocities derived by hand.
//
// For distance D, limits v, a: accelerating to v and back takes v^2 / a of
// distance. If D >= v^2 / a the profile is a trapezoid with t_a = v / a and
// cruise (D - v^2 / a) / v; otherwise a triangle with t_a = sqrt(D / a) and
// peak a * t_a. Total = 2 t_a + cruise.
#include <gtest/gtest.h>

#include "core/test_util.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "omni_core/angles.hpp"
#include "omni_core/motion_profile.hpp"

namespace {

using omni::ProfileState;
using omni::TrapezoidalProfile;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using omni_test::expectInvalid;

void expectState(const ProfileState& s, double pos, double vel, double tol, const char* what) {
  EXPECT_NEAR(s.position, pos, tol) << what;
  EXPECT_NEAR(s.velocity, vel, tol) << what;
}

// Samples the profile densely and checks continuity, bounds and that velocity
// is the derivative of position. With step h, the position change over one
// step is at most v_peak * h and the velocity change at most a * h; the
// midpoint rule (p(t+h) - p(t)) / h = (v(t) + v(t+h)) / 2 is exact for a
// piecewise-quadratic position except across a phase boundary, where the
// error is at most a * h / 2.
void checkContinuity(const TrapezoidalProfile& p, double a_max, double h) {
  ProfileState prev = p.sample(0.0);
  EXPECT_EQ(prev.position, 0.0);
  EXPECT_EQ(prev.velocity, 0.0);
  const int n = static_cast<int>(std::ceil(p.duration() / h)) + 10;
  for (int k = 1; k <= n; ++k) {
    const double t = k * h;
    const ProfileState s = p.sample(t);
    ASSERT_GE(s.position, prev.position - 1e-15) << "position went backwards at t = " << t;
    ASSERT_LE(s.position, p.distance() + 1e-15) << t;
    ASSERT_GE(s.velocity, 0.0) << t;
    ASSERT_LE(s.velocity, p.peakVelocity() + 1e-12) << t;
    ASSERT_LE(s.position - prev.position, p.peakVelocity() * h + 1e-12) << "position jump at " << t;
    ASSERT_LE(std::abs(s.velocity - prev.velocity), a_max * h + 1e-12) << "velocity jump at " << t;
    const double mean_v = 0.5 * (s.velocity + prev.velocity);
    ASSERT_NEAR((s.position - prev.position) / h, mean_v, 0.5 * a_max * h + 1e-9) << t;
    prev = s;
  }
  EXPECT_EQ(prev.position, p.distance());
  EXPECT_EQ(prev.velocity, 0.0);
}

// 1.2 m at 0.3 m/s, 0.5 m/s^2 (the follower's defaults over one side of the
// paper's square): v^2 / a = 0.18 m < 1.2 m, so a trapezoid:
//   t_a = 0.3 / 0.5 = 0.6 s, s_a = 0.5 * 0.5 * 0.6^2 = 0.09 m,
//   cruise = (1.2 - 0.18) / 0.3 = 3.4 s, total = 2 * 0.6 + 3.4 = 4.6 s.
TEST(TrapezoidalProfile, PaperSquareSideIsATrapezoid) {
  const TrapezoidalProfile p(1.2, 0.3, 0.5);
  EXPECT_NEAR(p.duration(), 4.6, 1e-12);
  EXPECT_EQ(p.peakVelocity(), 0.3);
  EXPECT_EQ(p.distance(), 1.2);
  expectState(p.sample(0.3), 0.5 * 0.5 * 0.09, 0.15, 1e-12, "mid-acceleration");
  expectState(p.sample(0.6), 0.09, 0.3, 1e-12, "end of acceleration");
  expectState(p.sample(2.3), 0.6, 0.3, 1e-12, "half time = half distance");
  expectState(p.sample(4.0), 1.2 - 0.09, 0.3, 1e-12, "start of deceleration");
  expectState(p.sample(4.3), 1.2 - 0.5 * 0.5 * 0.09, 0.15, 1e-12, "mid-deceleration");
  expectState(p.sample(4.6), 1.2, 0.0, 1e-12, "t = 4.6 s (the literal, within rounding)");
  EXPECT_EQ(p.sample(p.duration()).position, 1.2);  // the end is exact, not approximate
  EXPECT_EQ(p.sample(p.duration()).velocity, 0.0);
}

// 0.08 m at 0.3 m/s, 0.5 m/s^2: v^2 / a = 0.18 m > 0.08 m, so a triangle:
//   t_a = sqrt(0.08 / 0.5) = 0.4 s, peak = 0.5 * 0.4 = 0.2 m/s (< 0.3),
//   total = 0.8 s, half the distance (0.04 m) at t = 0.4 s.
TEST(TrapezoidalProfile, ShortMoveIsATriangleThatNeverReachesCruise) {
  const TrapezoidalProfile p(0.08, 0.3, 0.5);
  EXPECT_NEAR(p.duration(), 0.8, 1e-12);
  EXPECT_NEAR(p.peakVelocity(), 0.2, 1e-12);
  EXPECT_LT(p.peakVelocity(), 0.3);
  expectState(p.sample(0.2), 0.01, 0.1, 1e-12, "mid-acceleration");
  expectState(p.sample(0.4), 0.04, 0.2, 1e-12, "apex");
  expectState(p.sample(0.6), 0.07, 0.1, 1e-12, "mid-deceleration");
  expectState(p.sample(0.8), 0.08, 0.0, 1e-12, "t = 0.8 s");
  EXPECT_EQ(p.sample(p.duration()).position, 0.08);
  EXPECT_EQ(p.sample(p.duration()).velocity, 0.0);
}

// A 90 deg turn at the follower's yaw limits (1 rad/s, 2 rad/s^2):
// v^2 / a = 0.5 rad < pi / 2, so t_a = 0.5 s, cruise = (pi/2 - 0.5) / 1 s,
// total = 0.5 + pi / 2 = 2.0708 s.
TEST(TrapezoidalProfile, QuarterTurnInRadians) {
  const TrapezoidalProfile p(omni::kPi / 2.0, 1.0, 2.0);
  EXPECT_NEAR(p.duration(), 0.5 + omni::kPi / 2.0, 1e-12);
  EXPECT_NEAR(p.duration(), 2.0708, 1e-4);
  EXPECT_EQ(p.peakVelocity(), 1.0);
  expectState(p.sample(0.5), 0.25, 1.0, 1e-12, "end of acceleration");
  EXPECT_NEAR(p.sample(p.duration()).position, omni::kPi / 2.0, 0.0);
}

// Exactly D = v^2 / a: both branches must give t_a = v / a, no cruise, peak v.
// Just below and above, the duration must be continuous (no branch jump).
TEST(TrapezoidalProfile, TriangleTrapezoidBoundaryIsContinuous) {
  const TrapezoidalProfile at(0.18, 0.3, 0.5);
  EXPECT_NEAR(at.duration(), 1.2, 1e-12);
  EXPECT_NEAR(at.peakVelocity(), 0.3, 1e-12);
  const TrapezoidalProfile below(0.18 - 1e-9, 0.3, 0.5);
  const TrapezoidalProfile above(0.18 + 1e-9, 0.3, 0.5);
  EXPECT_NEAR(below.duration(), 1.2, 1e-7);
  EXPECT_NEAR(above.duration(), 1.2, 1e-7);
  EXPECT_LE(below.peakVelocity(), 0.3);
  EXPECT_NEAR(below.peakVelocity(), 0.3, 1e-7);
  EXPECT_EQ(above.peakVelocity(), 0.3);
}

TEST(TrapezoidalProfile, PositionAndVelocityAreContinuous) {
  checkContinuity(TrapezoidalProfile(1.2, 0.3, 0.5), 0.5, 1e-3);
  checkContinuity(TrapezoidalProfile(0.08, 0.3, 0.5), 0.5, 1e-3);
  checkContinuity(TrapezoidalProfile(omni::kPi, 1.0, 2.0), 2.0, 1e-3);
  checkContinuity(TrapezoidalProfile(0.18, 0.3, 0.5), 0.5, 1e-4);
}

// Left and right limits at each phase boundary agree.
TEST(TrapezoidalProfile, PhaseBoundariesHaveNoJumps) {
  const TrapezoidalProfile p(1.2, 0.3, 0.5);
  const double eps = 1e-9;
  for (double t_b : {0.6, 4.0}) {
    const ProfileState l = p.sample(t_b - eps);
    const ProfileState r = p.sample(t_b + eps);
    EXPECT_NEAR(l.position, r.position, 1e-9) << t_b;
    EXPECT_NEAR(l.velocity, r.velocity, 1e-8) << t_b;
  }
  const ProfileState end = p.sample(4.6 - eps);
  EXPECT_NEAR(end.position, 1.2, 1e-12);
  EXPECT_NEAR(end.velocity, 0.0, 1e-8);
}

TEST(TrapezoidalProfile, FinalPositionIsExactAndTimeIsClamped) {
  const TrapezoidalProfile p(1.2, 0.3, 0.5);
  for (double t : {p.duration(), p.duration() + 1e-12, p.duration() + 10.0, kInf}) {
    EXPECT_EQ(p.sample(t).position, 1.2) << t;
    EXPECT_EQ(p.sample(t).velocity, 0.0) << t;
  }
  for (double t : {0.0, -1.0, -kInf}) {
    EXPECT_EQ(p.sample(t).position, 0.0) << t;
    EXPECT_EQ(p.sample(t).velocity, 0.0) << t;
  }
}

// The profile is time-symmetric: p(t) + p(T - t) = D and v(t) = v(T - t).
TEST(TrapezoidalProfile, IsSymmetricInTime) {
  for (const TrapezoidalProfile& p :
       {TrapezoidalProfile(1.2, 0.3, 0.5), TrapezoidalProfile(0.08, 0.3, 0.5)}) {
    const double T = p.duration();
    for (int k = 0; k <= 100; ++k) {
      const double t = T * k / 100.0;
      const ProfileState a = p.sample(t);
      const ProfileState b = p.sample(T - t);
      EXPECT_NEAR(a.position + b.position, p.distance(), 1e-12) << t;
      EXPECT_NEAR(a.velocity, b.velocity, 1e-12) << t;
    }
  }
}

TEST(TrapezoidalProfile, ZeroDistanceHasZeroDuration) {
  const TrapezoidalProfile p(0.0, 0.3, 0.5);
  EXPECT_EQ(p.duration(), 0.0);
  EXPECT_EQ(p.peakVelocity(), 0.0);
  expectState(p.sample(0.0), 0.0, 0.0, 0.0, "t = 0");
  expectState(p.sample(1.0), 0.0, 0.0, 0.0, "t = 1");
  const TrapezoidalProfile def;
  EXPECT_EQ(def.duration(), 0.0);
  expectState(def.sample(0.5), 0.0, 0.0, 0.0, "default");
}

// Seeded sweep: the duration solves the hand formula, the profile never
// exceeds its limits, and the final sample is exactly the distance.
TEST(TrapezoidalProfile, RandomProfilesMatchClosedForm) {
  const unsigned seed = 20190501u;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(0.0, 3.0), vel(0.05, 2.0), acc(0.1, 5.0);
  for (int i = 0; i < 200; ++i) {
    const double D = dist(rng), v = vel(rng), a = acc(rng);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " case " << i << ": D = " << D
                                      << ", v = " << v << ", a = " << a);
    const TrapezoidalProfile p(D, v, a);
    const double expected =
        D >= v * v / a ? v / a + D / v : 2.0 * std::sqrt(D / a);  // 2 t_a + (D - v^2/a) / v
    EXPECT_NEAR(p.duration(), expected, 1e-12 * (1.0 + expected));
    EXPECT_LE(p.peakVelocity(), v * (1.0 + 1e-15));
    EXPECT_EQ(p.sample(p.duration()).position, D);
    EXPECT_NEAR(p.sample(0.5 * p.duration()).position, 0.5 * D, 1e-12);
  }
}

TEST(TrapezoidalProfile, InvalidArgumentsThrowNamingTheParameter) {
  expectInvalid([] { TrapezoidalProfile(-0.1, 0.3, 0.5); }, "profile.distance");
  expectInvalid([] { TrapezoidalProfile(kNaN, 0.3, 0.5); }, "profile.distance");
  expectInvalid([] { TrapezoidalProfile(kInf, 0.3, 0.5); }, "profile.distance");
  expectInvalid([] { TrapezoidalProfile(1.0, 0.0, 0.5); }, "profile.max_velocity");
  expectInvalid([] { TrapezoidalProfile(1.0, kNaN, 0.5); }, "profile.max_velocity");
  expectInvalid([] { TrapezoidalProfile(1.0, 0.3, -0.5); }, "profile.max_acceleration");
  expectInvalid([] { TrapezoidalProfile(1.0, 0.3, kInf); }, "profile.max_acceleration");
}

}  // namespace
