// Duty -> PWM compare + direction pin for the PG45 motors' 24 V H-bridges.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_fw/drivers/hbridge.hpp"

using omni_fw::drivers::HBridgeConfig;
using omni_fw::drivers::HBridgeOutput;
using omni_fw::drivers::mapDuty;

namespace {
// 20 kHz PWM from a 84 MHz timer clock: 4200 counts per period.
constexpr HBridgeConfig kCfg{4200, 0.02f, 0.95f};
static_assert(kCfg.valid(), "the example configuration is valid");
}  // namespace

TEST(HBridge, HalfDutyForwardIsHalfThePeriodWithTheDirectionPinLow) {
  const HBridgeOutput o = mapDuty(0.5f, kCfg);
  EXPECT_EQ(o.compare, 2100u);
  EXPECT_FALSE(o.reverse);
  EXPECT_FALSE(o.clamped);
}

TEST(HBridge, NegativeDutySetsTheDirectionPinAndUsesTheMagnitude) {
  const HBridgeOutput o = mapDuty(-0.25f, kCfg);
  EXPECT_EQ(o.compare, 1050u);
  EXPECT_TRUE(o.reverse);
}

TEST(HBridge, InsideTheDeadBandTheOutputIsOffAndTheDirectionDoesNotChatter) {
  for (float d : {0.0f, 0.019f, -0.019f, -0.0f}) {
    const HBridgeOutput o = mapDuty(d, kCfg);
    EXPECT_EQ(o.compare, 0u) << d;
    EXPECT_FALSE(o.reverse) << d;
    EXPECT_FALSE(o.clamped) << d;
  }
  EXPECT_EQ(mapDuty(0.02f, kCfg).compare, 84u);  // the dead band's edge is output
}

TEST(HBridge, BeyondMaxDutyIsClampedAndFlagged) {
  const HBridgeOutput f = mapDuty(1.5f, kCfg);
  EXPECT_EQ(f.compare, 3990u);  // 0.95 * 4200
  EXPECT_TRUE(f.clamped);
  const HBridgeOutput r = mapDuty(-2.0f, kCfg);
  EXPECT_EQ(r.compare, 3990u);
  EXPECT_TRUE(r.reverse);
  EXPECT_TRUE(r.clamped);
}

TEST(HBridge, NonFiniteCommandStopsTheMotor) {
  for (float d : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity()}) {
    const HBridgeOutput o = mapDuty(d, kCfg);
    EXPECT_EQ(o.compare, 0u);
    EXPECT_TRUE(o.clamped);
  }
}

TEST(HBridge, CompareIsMonotonicAndSymmetricOverTheWholeRange) {
  std::uint32_t previous = 0;
  for (int i = 0; i <= 1200; ++i) {
    const float d = static_cast<float>(i) / 1000.0f;  // 0 .. 1.2
    const HBridgeOutput fwd = mapDuty(d, kCfg), rev = mapDuty(-d, kCfg);
    ASSERT_GE(fwd.compare, previous) << d;
    ASSERT_LE(fwd.compare, 3990u) << d;
    ASSERT_EQ(fwd.compare, rev.compare) << d;
    previous = fwd.compare;
  }
}

TEST(HBridge, ConfigurationsThatCannotWorkAreInvalid) {
  EXPECT_FALSE((HBridgeConfig{1, 0.0f, 1.0f}.valid()));      // no PWM resolution
  EXPECT_FALSE((HBridgeConfig{70000, 0.0f, 1.0f}.valid()));  // beyond a 16-bit timer
  EXPECT_FALSE((HBridgeConfig{4200, 0.5f, 0.5f}.valid()));   // dead band swallows everything
  EXPECT_FALSE((HBridgeConfig{4200, -0.1f, 0.9f}.valid()));
  EXPECT_FALSE((HBridgeConfig{4200, 0.0f, 1.1f}.valid()));
  EXPECT_TRUE((HBridgeConfig{4200, 0.0f, 1.0f}.valid()));
}

TEST(HBridge, VoltageToDutyOnTheTwentyFourVoltSupply) {
  EXPECT_FLOAT_EQ(omni_fw::drivers::dutyFromVoltage(12.0f, 24.0f), 0.5f);
  EXPECT_FLOAT_EQ(omni_fw::drivers::dutyFromVoltage(-6.0f, 24.0f), -0.25f);
}
