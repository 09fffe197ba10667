// se2.hpp: exact-arc integration against analytic circles, small-angle branch.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omni_core/se2.hpp"

using namespace omni;

TEST(Se2, StraightLineAtHeading) {
  // Facing +90 deg, 1 m forward lands at (0, 1).
  const Pose2 p = integrateExact(Pose2{0.0, 0.0, kPi / 2.0}, BodyDelta{1.0, 0.0, 0.0});
  EXPECT_NEAR(p.x_m, 0.0, 1e-15);
  EXPECT_NEAR(p.y_m, 1.0, 1e-15);
}

TEST(Se2, QuarterCircleInOneStepIsExact) {
  // vx = 1 m/s, wz = pi/2 rad/s for 1 s: radius 2/pi, ends at (r, r) facing +90 deg.
  const double r = 2.0 / kPi;
  const Pose2 p = integrateExact(Pose2{}, BodyDelta{1.0, 0.0, kPi / 2.0});
  EXPECT_NEAR(p.x_m, r, 1e-15);
  EXPECT_NEAR(p.y_m, r, 1e-15);
  EXPECT_NEAR(p.yaw_rad, kPi / 2.0, 1e-15);
}

TEST(Se2, StrafeWhileSpinningTracesACircleAboutTheCentreOfRotation) {
  // Body twist (0, vy, wz): centre of rotation at (-vy/wz, 0) in the start frame.
  const double vy = 0.4, wz = 0.8, dt = 0.01;
  Pose2 p{};
  for (int i = 0; i < 500; ++i) p = integrateExact(p, BodyDelta{0.0, vy * dt, wz * dt});
  const double cx = -vy / wz;
  EXPECT_NEAR(std::hypot(p.x_m - cx, p.y_m), std::abs(vy / wz), 1e-12);
  EXPECT_NEAR(p.yaw_rad, wrapToPi(wz * 5.0), 1e-12);
}

TEST(Se2, ManySmallStepsEqualOneBigStep) {
  const BodyDelta total{0.7, -0.3, 2.5};
  const Pose2 one = integrateExact(Pose2{0.1, 0.2, 0.3}, total);
  Pose2 many{0.1, 0.2, 0.3};
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    many = integrateExact(many, BodyDelta{total.dx_m / n, total.dy_m / n, total.dyaw_rad / n});
  }
  EXPECT_NEAR(one.x_m, many.x_m, 1e-12);
  EXPECT_NEAR(one.y_m, many.y_m, 1e-12);
  EXPECT_NEAR(angleDifference(one.yaw_rad, many.yaw_rad), 0.0, 1e-12);
}

TEST(Se2, SmallAngleBranchMatchesTheExactCoefficients) {
  // On both sides of the branch threshold the coefficients equal the exact
  // sin(t)/t and (1 - cos t)/t, evaluated in long double, to ~2 ulp (the naive 1 - cos t loses 8
  // digits at 1e-4).
  for (double t :
       {0.0, 1e-9, 3e-5, kSmallAngleRad * 0.999, kSmallAngleRad * 1.001, 1e-3, 0.5, -0.7, 3.0}) {
    SCOPED_TRACE(testing::Message() << "t = " << t);
    double a, b;
    arcCoefficients(t, a, b);
    const long double lt = t;
    const long double ra = t == 0.0 ? 1.0L : std::sin(lt) / lt;
    const long double h = std::sin(lt / 2.0L);
    const long double rb = t == 0.0 ? 0.0L : 2.0L * h * h / lt;
    EXPECT_NEAR(a, static_cast<double>(ra), 4e-16);
    EXPECT_NEAR(b, static_cast<double>(rb), 4e-16 * std::abs(static_cast<double>(rb)));
  }
}

TEST(Se2, RelativePoseInvertsCompose) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a{u(rng), u(rng), wrapToPi(u(rng))};
    const Pose2 d{u(rng), u(rng), wrapToPi(u(rng))};
    SCOPED_TRACE(testing::Message() << "seed 42 sample " << i);
    const Pose2 b = compose(a, d);
    const Pose2 back = relativePose(a, b);
    ASSERT_NEAR(back.x_m, d.x_m, 1e-12);
    ASSERT_NEAR(back.y_m, d.y_m, 1e-12);
    ASSERT_NEAR(angleDifference(back.yaw_rad, d.yaw_rad), 0.0, 1e-12);
  }
}

TEST(Se2, WorldBodyRotationRoundTrip) {
  double bx, by, wx, wy;
  worldToBody(kPi / 2.0, 1.0, 0.0, bx, by);  // facing +y, world +x is body -y (right)
  EXPECT_NEAR(bx, 0.0, 1e-15);
  EXPECT_NEAR(by, -1.0, 1e-15);
  bodyToWorld(kPi / 2.0, bx, by, wx, wy);
  EXPECT_NEAR(wx, 1.0, 1e-15);
  EXPECT_NEAR(wy, 0.0, 1e-15);
}
