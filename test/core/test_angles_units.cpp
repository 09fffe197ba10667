// angles.hpp and units.hpp: wrapping, differences, blends and unit conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omni_core/angles.hpp"
#include "omni_core/units.hpp"

using namespace omni;

TEST(Angles, WrapToPiKnownValues) {
  EXPECT_DOUBLE_EQ(wrapToPi(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapToPi(kPi), -kPi);  // half-open interval [-pi, pi)
  EXPECT_DOUBLE_EQ(wrapToPi(-kPi), -kPi);
  EXPECT_NEAR(wrapToPi(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrapToPi(-3.0 * kPi / 2.0), kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrapToPi(degToRad(540.0 + 10.0)), degToRad(-170.0), 1e-12);
  EXPECT_NEAR(wrapToPi(100.0 * kTwoPi + 0.25), 0.25, 1e-12);
}

TEST(Angles, WrapToTwoPi) {
  EXPECT_DOUBLE_EQ(wrapToTwoPi(0.0), 0.0);
  EXPECT_NEAR(wrapToTwoPi(-kPi / 2.0), 3.0 * kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrapToTwoPi(5.0 * kTwoPi + 1.0), 1.0, 1e-12);
  EXPECT_LT(wrapToTwoPi(-1e-18), kTwoPi);  // must not return exactly 2 pi
}

TEST(Angles, NonFiniteStaysNonFinite) {
  EXPECT_TRUE(std::isnan(wrapToPi(std::nan(""))));
  EXPECT_TRUE(std::isinf(wrapToPi(INFINITY)));
}

TEST(Angles, DifferenceTakesTheShortWayAcrossPi) {
  // 179 deg to -179 deg is +2 deg, not -358 deg.
  EXPECT_NEAR(radToDeg(angleDifference(degToRad(-179.0), degToRad(179.0))), 2.0, 1e-12);
  EXPECT_NEAR(radToDeg(angleDifference(degToRad(179.0), degToRad(-179.0))), -2.0, 1e-12);
}

TEST(Angles, BlendOnTheCircle) {
  // The paper's eq. (17) averaged arithmetically gives 0 for 179/-179 deg;
  // on the circle the midpoint is 180 deg (= -180 in [-pi, pi)).
  const double mid = blendAngles(degToRad(179.0), degToRad(-179.0), 0.5);
  EXPECT_NEAR(std::abs(radToDeg(mid)), 180.0, 1e-9);
  EXPECT_NEAR(blendAngles(0.2, 0.4, 0.25), 0.25, 1e-15);
}

TEST(Angles, RandomizedWrapIsIdempotentAndCongruent) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  for (int i = 0; i < 20000; ++i) {
    const double a = u(rng);
    SCOPED_TRACE(testing::Message() << "seed 20261213, sample " << i << ", angle " << a);
    const double w = wrapToPi(a);
    ASSERT_GE(w, -kPi);
    ASSERT_LT(w, kPi);
    ASSERT_EQ(wrapToPi(w), w);
    ASSERT_NEAR(std::remainder(a - w, kTwoPi), 0.0, 1e-9);
  }
}

TEST(Units, RpmRadPerSec) {
  EXPECT_NEAR(rpmToRadPerSec(60.0), kTwoPi, 1e-15);
  EXPECT_NEAR(rpmToRadPerSec(150.0), 15.707963267948966, 1e-12);
  EXPECT_NEAR(radPerSecToRpm(rpmToRadPerSec(123.4)), 123.4, 1e-12);
  EXPECT_DOUBLE_EQ(radToDeg(kPi), 180.0);
  EXPECT_DOUBLE_EQ(cmToM(120.0), 1.2);
  EXPECT_DOUBLE_EQ(mToCm(0.5), 50.0);
}
