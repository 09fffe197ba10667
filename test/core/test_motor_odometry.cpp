// motor_odometry.hpp: least-squares odometry from the four motor encoders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "omni_core/motor_odometry.hpp"
#include "omni_core/presets.hpp"

using namespace omni;

namespace {
constexpr double kR = 0.05, kD = 0.24;
constexpr double kCountsPerWheelRev = 2000.0 * 19.2;  // 500-line encoder x4 on a 19.2:1 gearbox

/// Emits raw counter values of `bits` width for a given wheel angle history.
struct MotorCountSynth {
  int bits;
  std::array<double, 4> angle_rad{};
  std::array<std::uint32_t, 4> raw(const std::array<std::int64_t, 4>& offset) const {
    std::array<std::uint32_t, 4> out{};
    const std::uint64_t mask = bits == 32 ? 0xFFFFFFFFull : ((1ull << bits) - 1);
    for (int i = 0; i < 4; ++i) {
      const auto c =
          static_cast<std::int64_t>(std::floor(angle_rad[i] / kTwoPi * kCountsPerWheelRev));
      out[i] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(c + offset[i]) & mask);
    }
    return out;
  }
};
}  // namespace

TEST(MotorOdometry, ConstantTwistMatchesTheAnalyticArcAcrossCounterWrap) {
  // Forward 0.4 m/s while turning 0.3 rad/s for 8 s; the 16-bit counters start
  // near their top, so they wrap many times (38400 counts a wheel revolution).
  const OmniKinematics<4> kin(presets::paperXBase(kR, kD));
  MotorOdometry<4> odo(kin, kCountsPerWheelRev, 16);
  MotorCountSynth synth{16};
  const std::array<std::int64_t, 4> offset{65000, 65500, 12, 40000};
  const Twist2 twist{0.4, 0.0, 0.3};
  const WheelVector<4> w = kin.inverse(twist);
  const double dt = 0.01;
  odo.update(synth.raw(offset));
  Pose2 p{};
  for (int i = 0; i < 800; ++i) {
    for (int k = 0; k < 4; ++k) synth.angle_rad[k] += w[k] * dt;
    p = integrateExact(p, odo.update(synth.raw(offset)));
  }
  const Pose2 truth = expBodyDelta(BodyDelta{0.4 * 8.0, 0.0, 0.3 * 8.0});
  // One count is 2 pi / 38400 rad = 8.2 um of rim travel: sub-millimetre.
  EXPECT_NEAR(p.x_m, truth.x_m, 2e-4);
  EXPECT_NEAR(p.y_m, truth.y_m, 2e-4);
  EXPECT_NEAR(angleDifference(p.yaw_rad, truth.yaw_rad), 0.0, 2e-4);
}

TEST(MotorOdometry, FightingWheelsProduceNoMotion) {
  // Slip pattern (1, -1, 1, -1) is invisible to least squares (J^T n = 0).
  const OmniKinematics<4> kin(presets::paperXBase(kR, kD));
  MotorOdometry<4> odo(kin, kCountsPerWheelRev, 32);
  odo.update({0, 0, 0, 0});
  const BodyDelta d =
      odo.update({100, static_cast<std::uint32_t>(-100), 100, static_cast<std::uint32_t>(-100)});
  EXPECT_NEAR(d.dx_m, 0.0, 1e-15);
  EXPECT_NEAR(d.dy_m, 0.0, 1e-15);
  EXPECT_NEAR(d.dyaw_rad, 0.0, 1e-15);
  EXPECT_NEAR(odo.lastWheelDeltasRad()[1], -100.0 * kTwoPi / kCountsPerWheelRev, 1e-15);
}

TEST(MotorOdometry, HandDerivedSpin) {
  // All four wheels +3840 counts = 0.1 rev = 0.2 pi rad; dyaw = R * angle / d.
  const OmniKinematics<4> kin(presets::paperXBase(kR, kD));
  MotorOdometry<4> odo(kin, kCountsPerWheelRev, 32);
  odo.update({10, 10, 10, 10});
  const BodyDelta d = odo.update({3850, 3850, 3850, 3850});
  EXPECT_NEAR(d.dyaw_rad, kR * 0.2 * kPi / kD, 1e-12);
  EXPECT_NEAR(d.dx_m, 0.0, 1e-15);
}

TEST(MotorOdometry, ValidationNamesTheParameter) {
  const OmniKinematics<4> kin(presets::paperXBase(kR, kD));
  try {
    MotorOdometry<4> odo(kin, -5.0, 16);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor_encoder.counts_per_rev"), std::string::npos)
        << e.what();
  }
}
