// The firmware core's safety against a fake board: the gain check of
// SET_GAINS (the hostile sets are refused), the bridges cut by the watchdog
// and the stop whatever the loops say, and the runaway latch's timing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "fake_hal.hpp"
#include "omni_fw/firmware.hpp"
#include "omni_fw/wheel_loop_check.hpp"

using omni_fw::Config;
using omni_fw::Firmware;
using omni_fw::WheelGainCheck;
using omni_fw_test::FakeHal;
using omni_fw_test::ofType;
namespace proto = omni::protocol;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kTwoPi = 6.283185307179586;

struct Gains {
  float kp, ti, td;
};
// The sets the old check (finite kp > 0, ti > 0, td >= 0) acknowledged, each
// of which kept the wheels turning through zero set points and the watchdog.
constexpr Gains kHostile[] = {
    {1e6f, kInf, 0.0f}, {1.0f, 1e-30f, 0.0f}, {100.0f, 1e-4f, 1.0f}, {3e38f, 1e-38f, 3e38f}};
// Inside the old check, just outside the new bound: the default gains
// (4.56, 7.6 ms, 1.9 ms) without their D term; the model accepts kp up to
// 2.76 with this ti and no D (docs/firmware.md).
constexpr Gains kDefaultWithoutD = {4.56f, 0.0076f, 0.0f};

/// Four wheels turning at given speeds on the fake board's counters.
struct FakeWheel {
  double speed_rad_s = 0.0;     ///< all four wheels
  double wheel1_rad_s = kNaN;   ///< wheel 1 alone, if set
  double count[4] = {};
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  void advance(FakeHal& hal, std::uint32_t counts_per_rev) {
    for (int i = 0; i < 4; ++i) {
      const double w = (i == 1 && !std::isnan(wheel1_rad_s)) ? wheel1_rad_s : speed_rad_s;
      count[i] += w * counts_per_rev / kTwoPi * 1e-3;
      hal.motor[static_cast<std::size_t>(i)] =
          static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround(count[i])));
    }
  }
};

void tickWith(Firmware& fw, FakeHal& hal, FakeWheel& w, int ticks) {
  for (int k = 0; k < ticks; ++k) {
    w.advance(hal, fw.config().motor_counts_per_rev);
    fw.poll();
    fw.tick();
    hal.now_us += 1000;
  }
}

void openSession(Firmware& fw, FakeHal& hal) {
  proto::HelloMsg h;
  h.host_nonce = 7;
  hal.hostSends(h, 0);
  fw.poll();
  hal.framesSent();
}

/// The firmware's defaults with robot.yaml's 1 ms D filter (the firmware's
/// own default is 2 ms, with which robot.yaml's gains fail the margin).
Config robotConfig() {
  Config c;
  c.derivative_filter_tau_s = 0.001f;
  return c;
}

proto::SetSpeedsMsg speeds(std::int16_t v) {
  proto::SetSpeedsMsg m;
  m.speed_raw = {v, v, v, v};
  return m;
}

}  // namespace

// Each hostile set: refused by the check, answered kBadValue on the wire,
// the gains in force unchanged. The default and the firmware's default pass.
TEST(FirmwareSafety, HostileGainSetsAnswerBadValue) {
  const omni_fw::WheelLoopModel m = omni_fw::wheelLoopModel(robotConfig());
  EXPECT_EQ(omni_fw::checkWheelGains(4.56, 0.0076, 0.0019, m), WheelGainCheck::kOk);
  EXPECT_EQ(omni_fw::checkWheelGains(3.0, 0.02, 0.003, omni_fw::wheelLoopModel(Config{})),
            WheelGainCheck::kOk);
  // robot.yaml's gains need its 1 ms D filter: with 2 ms the margin is gone.
  EXPECT_NE(omni_fw::checkWheelGains(4.56, 0.0076, 0.0019, omni_fw::wheelLoopModel(Config{})),
            WheelGainCheck::kOk);
  FakeHal hal;
  Firmware fw(hal, robotConfig());
  openSession(fw, hal);
  std::uint16_t seq = 1;
  for (const Gains& g : kHostile) {
    EXPECT_NE(omni_fw::checkWheelGains(g.kp, g.ti, g.td, m), WheelGainCheck::kOk) << g.kp;
    hal.hostSends(proto::SetGainsMsg{g.kp, g.ti, g.td}, seq++);
    fw.poll();
    const auto acks = ofType(hal.framesSent(), proto::MsgType::kAck);
    ASSERT_EQ(acks.size(), 1u);
    proto::AckMsg a;
    ASSERT_TRUE(proto::unpack(acks[0], a));
    EXPECT_EQ(a.result, static_cast<std::uint8_t>(proto::AckResult::kBadValue)) << g.kp;
  }
  EXPECT_EQ(fw.setGains(kDefaultWithoutD.kp, kDefaultWithoutD.ti, kDefaultWithoutD.td),
            proto::AckResult::kBadValue);
  EXPECT_EQ(fw.counters().gain_changes, 0u);
  EXPECT_FLOAT_EQ(fw.config().kp_v_per_rad_s, robotConfig().kp_v_per_rad_s);
  EXPECT_EQ(fw.setGains(4.56f, 0.0076f, 0.0019f), proto::AckResult::kOk);
}

// The boot config obeys the same check (robot.yaml's schema applies it too).
TEST(FirmwareSafety, HostileBootGainsAreAConfigError) {
  for (const Gains& g : kHostile) {
    Config c;
    c.kp_v_per_rad_s = g.kp;
    c.ti_s = g.ti;
    c.td_s = g.td;
    EXPECT_EQ(omni_fw::validate(c), omni_fw::ConfigError::kGains) << g.kp;
  }
}

// The margin: kp just inside the P-only bound passes, 1.02x it does not.
TEST(FirmwareSafety, TheBoundIsTheMargin) {
  const omni_fw::WheelLoopModel m = omni_fw::wheelLoopModel(Config{});
  double lo = 0.0, hi = 0.0;
  ASSERT_TRUE(omni_fw::acceptedKpRange(std::numeric_limits<double>::infinity(), 0.0, m, lo, hi));
  EXPECT_EQ(omni_fw::checkWheelGains(0.99 * hi, std::numeric_limits<double>::infinity(), 0.0, m),
            WheelGainCheck::kOk);
  EXPECT_EQ(omni_fw::checkWheelGains(1.02 * hi, std::numeric_limits<double>::infinity(), 0.0, m),
            WheelGainCheck::kUnstable);
  // No set with ti = 1e-30 passes, whatever kp: the message says so.
  EXPECT_FALSE(omni_fw::acceptedKpRange(1e-30, 0.0, m, lo, hi));
}

// The watchdog cuts the bridges while the wheel still turns (the loops
// would brake: duty != 0) and keeps them cut until the next SET_SPEEDS.
TEST(FirmwareSafety, WatchdogCutsTheBridgesUntilTheNextSetPoint) {
  FakeHal hal;
  Firmware fw(hal, Config{});
  openSession(fw, hal);
  FakeWheel w;
  w.speed_rad_s = 5.0;
  hal.hostSends(speeds(2500), 1);  // 5 rad/s
  tickWith(fw, hal, w, 499);
  EXPECT_FALSE(fw.bridgeCut());
  tickWith(fw, hal, w, 2);
  EXPECT_TRUE(fw.bridgeCut());
  w.speed_rad_s = 4.0;  // coasting: a loop on a zero set point would drive
  tickWith(fw, hal, w, 100);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(hal.command[i].duty, 0.0f) << i;
    EXPECT_EQ(fw.outputV(i), 0.0f) << i;
  }
  EXPECT_NE(fw.flags() & proto::kFlagWatchdogStop, 0);
  hal.hostSends(speeds(0), 2);
  tickWith(fw, hal, w, 1);
  EXPECT_FALSE(fw.bridgeCut());
  EXPECT_GT(hal.command[0].duty, 0.0f);  // the loop brakes the turning wheel again
}

// stopAndCutBridges (the emulator's stop) holds the bridges at duty 0 too,
// until the next SET_SPEEDS.
TEST(FirmwareSafety, StopHoldsTheBridgesCut) {
  FakeHal hal;
  Firmware fw(hal, Config{});
  FakeWheel w;
  w.speed_rad_s = 3.0;
  fw.commandSpeeds({1500, 1500, 1500, 1500}, 1);
  tickWith(fw, hal, w, 50);
  fw.stopAndCutBridges();
  tickWith(fw, hal, w, 100);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(hal.command[i].duty, 0.0f) << i;
  fw.commandSpeeds({0, 0, 0, 0}, 2);
  tickWith(fw, hal, w, 1);
  EXPECT_GT(hal.command[0].duty, 0.0f);
}

// A wheel turning against its set point by more than 10 % of the set-point
// limit latches after 50 ms + one tick: bit 1, PLANT_FAULT, all four bridges
// at duty 0, a SET_SPEEDS does not clear it; a reboot does.
TEST(FirmwareSafety, WrongWayWheelLatchesAfter50Ms) {
  FakeHal hal;
  Config c;
  Firmware fw(hal, c);
  FakeWheel w;
  fw.commandSpeeds({2500, 2500, 2500, 2500}, 1);  // +5 rad/s
  w.speed_rad_s = 0.0;
  tickWith(fw, hal, w, 20);
  // Only wheel 1 turns the wrong way; the others follow their set points.
  w.speed_rad_s = 5.0;
  w.wheel1_rad_s = -6.0;
  int first_out = -1, latched_at = -1;
  for (int k = 0; k < 200 && latched_at < 0; ++k) {
    tickWith(fw, hal, w, 1);
    if (first_out < 0 && fw.measuredRadS(1) < -0.1f * c.max_wheel_speed_rad_s) first_out = k;
    if (fw.runawayWheels() != 0) latched_at = k;
  }
  ASSERT_GE(first_out, 0);
  EXPECT_EQ(latched_at - first_out, 50);  // out for 51 ticks: "more than 50 ms"
  EXPECT_EQ(fw.runawayWheels(), 0x2u);
  EXPECT_NE(fw.flags() & proto::kFlagPlantFault, 0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(hal.command[i].duty, 0.0f) << i;
  fw.commandSpeeds({2500, 2500, 2500, 2500}, 2);
  tickWith(fw, hal, w, 10);
  EXPECT_EQ(fw.runawayWheels(), 0x2u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(hal.command[i].duty, 0.0f) << i;
  fw.reboot(99);
  EXPECT_EQ(fw.runawayWheels(), 0u);
}

// A legitimate reversal (the wheel decelerating through zero toward a new
// set point of the other sign within 50 ms) does not latch.
TEST(FirmwareSafety, ReversalWithin50MsDoesNotLatch) {
  FakeHal hal;
  Firmware fw(hal, Config{});
  FakeWheel w;
  w.speed_rad_s = 10.0;
  fw.commandSpeeds({5000, 5000, 5000, 5000}, 1);
  tickWith(fw, hal, w, 50);
  fw.commandSpeeds({-5000, -5000, -5000, -5000}, 2);
  for (int k = 0; k < 60; ++k) {  // 10 -> -10 rad/s in 60 ms (333 rad/s^2)
    w.speed_rad_s = 10.0 - 20.0 * (k + 1) / 60.0;
    tickWith(fw, hal, w, 1);
  }
  tickWith(fw, hal, w, 200);
  EXPECT_EQ(fw.runawayWheels(), 0u);
}
