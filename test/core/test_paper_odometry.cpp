// paper/odometry.hpp: the paper's literal eq. (12)-(19), and the size of its
// errors next to the exact follower odometry on the same counts.
#include <gtest/gtest.h>

#include <cmath>

#include "core/odometry_fixtures.hpp"
#include "omni_core/follower_odometry.hpp"
#include "omni_core/paper/odometry.hpp"

using namespace omni;
using omni::paper::PaperOdometry;
using omni::paper::PaperOdometryConfig;

namespace {
constexpr double kDenc = 0.2, kDiam = 0.058, kCpr = 2000.0;
PaperOdometryConfig paperConfig(bool wrap_safe) {
  PaperOdometryConfig c;
  c.wheel_diameter_m = {kDiam, kDiam, kDiam};
  c.counts_per_rev = {kCpr, kCpr, kCpr};
  c.encoder_distance_m = kDenc;
  c.wrap_safe_blend = wrap_safe;
  return c;
}
}  // namespace

TEST(PaperOdometry, StraightLinesWithoutRotationAreRight) {
  // Pure translation (1.2 m along x, then -1.2 m along y): no rotation enters
  // any encoder, and eq. (13)-(19) are exact up to quantisation.
  const FollowerOdometry model(presets::paperFollowerLayout(kDenc, kDiam, kCpr));
  omni_test::FollowerCountSynth synth(model);
  PaperOdometry paper(paperConfig(false));
  Pose2 p{};
  for (int i = 0; i < 400; ++i) p = paper.update(synth.step({0.003, 0.0, 0.0}), 0.0);
  for (int i = 0; i < 400; ++i) p = paper.update(synth.step({0.0, -0.003, 0.0}), 0.0);
  EXPECT_NEAR(p.x_m, 1.2, 2e-4);
  EXPECT_NEAR(p.y_m, -1.2, 2e-4);
  EXPECT_NEAR(p.yaw_rad, 0.0, 1e-3);
}

TEST(PaperOdometry, HandDerivedTotalsAndHeading) {
  // 1000 counts on enc1 = 1000 * pi * 0.058 / 2000 = 0.0911 m of X_distance;
  // enc2 = enc3 = 500 counts = 0.04555 m each: theta = (2 * 0.04555) / 0.4 = 0.2278 rad.
  PaperOdometry paper(paperConfig(false));
  const Pose2 p = paper.update({1000, 500, 500}, 0.2278);
  const double k = kPi * kDiam / kCpr;
  EXPECT_NEAR(paper.encoderHeadingRad(), 1000 * k / (2 * kDenc), 1e-12);
  const double psi = 0.5 * paper.encoderHeadingRad() + 0.5 * 0.2278;
  EXPECT_NEAR(p.yaw_rad, psi, 1e-12);
  // (18)-(19), psi counter-clockwise: X = Xd cos psi - Yd sin psi.
  EXPECT_NEAR(p.x_m, 1000 * k * std::cos(psi) - 500 * k * std::sin(psi), 1e-12);
  EXPECT_NEAR(p.y_m, 500 * k * std::cos(psi) + 1000 * k * std::sin(psi), 1e-12);
}

TEST(PaperOdometry, TurningPathShowsTheTotalsRotationError) {
  // Drive 1 m forward, turn 90 deg in place, drive 1 m forward: truth (1, 1).
  // Eq. (18)-(19) rotate all the totals by the final heading and eq. (13)
  // books the turn's 0.314 m of enc1 travel as x.
  const FollowerOdometry model(presets::paperFollowerLayout(kDenc, kDiam, kCpr));
  omni_test::FollowerCountSynth synth(model);
  PaperOdometry paper(paperConfig(true));
  Pose2 exact{};
  Pose2 literal{};
  double yaw = 0.0;
  auto drive = [&](const BodyDelta& d, int n) {
    for (int i = 0; i < n; ++i) {
      const auto counts = synth.step(d);
      yaw += d.dyaw_rad;
      exact = integrateExact(exact, model.deltaFromCounts(counts));
      literal = paper.update(counts, yaw);
    }
  };
  drive({0.005, 0.0, 0.0}, 200);
  drive({0.0, 0.0, kPi / 2.0 / 200.0}, 200);
  drive({0.005, 0.0, 0.0}, 200);
  EXPECT_NEAR(exact.x_m, 1.0, 1e-3);
  EXPECT_NEAR(exact.y_m, 1.0, 1e-3);
  // Literal: totals Xd = 2 m + d*pi/2 (0.314), Yd = +0.314 (enc2 sees the turn),
  // rotated by 90 deg: X = -Yd = -0.314, Y = Xd = 2.314.
  EXPECT_NEAR(literal.x_m, -kDenc * kPi / 2.0, 2e-3);
  EXPECT_NEAR(literal.y_m, 2.0 + kDenc * kPi / 2.0, 2e-3);
}

TEST(PaperOdometry, LiteralBlendFailsAcross180Degrees) {
  // Heading 179 deg from the encoders and -179 deg from the IMU: the printed
  // eq. (17) averages to 0 deg (facing the other way); the wrap-safe blend
  // gives 180 deg.
  const double k = kPi * kDiam / kCpr;
  const auto counts = static_cast<std::int64_t>(std::llround(degToRad(179.0) * kDenc / k));
  PaperOdometry literal(paperConfig(false));
  PaperOdometry safe(paperConfig(true));
  const Pose2 a = literal.update({0, counts, counts}, degToRad(-179.0));
  const Pose2 b = safe.update({0, counts, counts}, degToRad(-179.0));
  EXPECT_NEAR(std::abs(radToDeg(a.yaw_rad)), 0.0, 0.1);
  EXPECT_NEAR(std::abs(radToDeg(b.yaw_rad)), 180.0, 0.1);
}

TEST(PaperOdometry, Validation) {
  PaperOdometryConfig c = paperConfig(false);
  c.encoder_distance_m = 0.0;
  try {
    PaperOdometry p(c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("paper.encoder_distance_m"), std::string::npos)
        << e.what();
  }
}
