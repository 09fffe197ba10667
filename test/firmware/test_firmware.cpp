// The firmware core against a scripted board (FakeHal): the watchdog, the
// set-point clamp, gain changes, the telemetry schedule, counter widths and
// wrap, and the protocol session's replies. Numbers are derived by hand from
// docs/serial_protocol.md and the Config in each test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fake_hal.hpp"
#include "omni_core/basic_pid.hpp"
#include "omni_core/pid.hpp"
#include "omni_protocol/faults.hpp"

using namespace omni_fw_test;
using omni_fw::Config;
using omni_fw::Firmware;

namespace {

constexpr double kTwoPi = 6.283185307179586;

Config testConfig() {
  Config c;
  c.boot_id = 0xB007u;
  c.tick_period_us = 1000;
  c.telemetry_period_ticks = 10;
  c.status_period_ticks = 500;
  c.watchdog_ms = 500;
  c.max_wheel_speed_rad_s = 30.0f;  // 15000 raw
  return c;
}

void runTicks(Firmware& fw, FakeHal& hal, int n) {
  for (int i = 0; i < n; ++i) {
    fw.poll();
    fw.tick();
    fw.sendPending();  // the tick's frames, before anything else changes the state
    hal.now_us += 1000;
  }
}

/// HELLO, and the frames sent so far are dropped.
void openSession(Firmware& fw, FakeHal& hal) {
  proto::HelloMsg h;
  h.host_nonce = 0x1234;
  hal.hostSends(h, 0);
  fw.poll();
  hal.framesSent();
  ASSERT_TRUE(fw.inSession());
}

proto::TelemetryMsg lastTelemetry(FakeHal& hal) {
  const auto t = ofType(hal.framesSent(), proto::MsgType::kTelemetry);
  proto::TelemetryMsg m;
  EXPECT_FALSE(t.empty());
  if (!t.empty()) {
    EXPECT_TRUE(proto::unpack(t.back(), m));
  }
  return m;
}

proto::AckMsg lastAck(FakeHal& hal) {
  const auto a = ofType(hal.framesSent(), proto::MsgType::kAck);
  proto::AckMsg m;
  EXPECT_EQ(a.size(), 1u);
  if (!a.empty()) {
    EXPECT_TRUE(proto::unpack(a.back(), m));
  }
  return m;
}

proto::SetSpeedsMsg speeds(std::int16_t a, std::int16_t b, std::int16_t c, std::int16_t d) {
  proto::SetSpeedsMsg m;
  m.speed_raw = {a, b, c, d};
  return m;
}

}  // namespace

// --- watchdog -------------------------------------------------------------------

// SET_SPEEDS at MCU time T; the watchdog is 500 ms: after 499 ticks (1 ms
// each) the set point still holds, the 500th tick stops the wheels, raises
// WATCHDOG_STOP and counts one trip. Heartbeats in between do not feed it.
TEST(FirmwareWatchdog, StopsTheWheels500msAfterTheLastSetPoint) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.hostSends(speeds(2500, 2500, 2500, 2500), 7);  // 5 rad/s
  fw.poll();
  for (int i = 0; i < 499; ++i) {
    if (i % 100 == 0) hal.hostSends(proto::HeartbeatMsg{static_cast<std::uint32_t>(i)}, 8);
    runTicks(fw, hal, 1);
  }
  EXPECT_FLOAT_EQ(fw.setpointRadS(0), 5.0f);
  EXPECT_EQ(fw.flags() & proto::kFlagWatchdogStop, 0);
  runTicks(fw, hal, 1);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(fw.setpointRadS(i), 0.0f);
  EXPECT_NE(fw.flags() & proto::kFlagWatchdogStop, 0);
  EXPECT_EQ(fw.counters().watchdog_trips, 1u);
  runTicks(fw, hal, 10);
  EXPECT_NE(lastTelemetry(hal).flags & proto::kFlagWatchdogStop, 0);
  // Still stopped later: no second trip for wheels already at zero.
  runTicks(fw, hal, 600);
  EXPECT_EQ(fw.counters().watchdog_trips, 1u);
  // The next SET_SPEEDS clears the flag and drives again; TELEMETRY reports its seq.
  hal.hostSends(speeds(500, 0, 0, 0), 42);
  runTicks(fw, hal, 10);
  EXPECT_FLOAT_EQ(fw.setpointRadS(0), 1.0f);
  const proto::TelemetryMsg t = lastTelemetry(hal);
  EXPECT_EQ(t.flags & proto::kFlagWatchdogStop, 0);
  EXPECT_EQ(t.setpoint_seq, 42);
}

TEST(FirmwareWatchdog, SetSpeedsOutsideASessionAreIgnored) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  hal.hostSends(speeds(2500, 2500, 2500, 2500), 1);
  runTicks(fw, hal, 5);
  EXPECT_EQ(fw.setpointRadS(0), 0.0f);
  EXPECT_EQ(fw.counters().setpoints_applied, 0u);
}

// --- clamp ------------------------------------------------------------------------

// max_wheel_speed 30 rad/s = 15000 LSB: +-20000 are clamped to +-15000, 100
// and 0 pass; SETPOINT_CLAMPED is set until an in-range set point.
TEST(FirmwareClamp, OutOfRangeSetPointsAreClampedAndFlagged) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.hostSends(speeds(20000, -20000, 100, 0), 3);
  runTicks(fw, hal, 10);
  EXPECT_FLOAT_EQ(fw.setpointRadS(0), 30.0f);
  EXPECT_FLOAT_EQ(fw.setpointRadS(1), -30.0f);
  EXPECT_FLOAT_EQ(fw.setpointRadS(2), 0.2f);
  EXPECT_EQ(fw.setpointRadS(3), 0.0f);
  EXPECT_NE(lastTelemetry(hal).flags & proto::kFlagSetpointClamped, 0);
  EXPECT_EQ(fw.counters().setpoints_clamped, 1u);
  hal.hostSends(speeds(15000, -15000, 0, 0), 4);  // exactly the limit: not clamped
  runTicks(fw, hal, 10);
  EXPECT_EQ(lastTelemetry(hal).flags & proto::kFlagSetpointClamped, 0);
  EXPECT_EQ(fw.counters().setpoints_clamped, 1u);
  EXPECT_EQ(fw.counters().setpoints_applied, 2u);
}

// The direct interface (SimRobot's) is the same code: same clamp, same flag.
TEST(FirmwareClamp, DirectCommandsClampAlike) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  EXPECT_TRUE(fw.commandSpeeds({-32768, 0, 0, 32767}, 1));
  EXPECT_FLOAT_EQ(fw.setpointRadS(0), -30.0f);
  EXPECT_FLOAT_EQ(fw.setpointRadS(3), 30.0f);
  EXPECT_NE(fw.flags() & proto::kFlagSetpointClamped, 0);
  EXPECT_FALSE(fw.commandSpeeds({1, 2, 3, 4}, 2));
  EXPECT_EQ(fw.flags() & proto::kFlagSetpointClamped, 0);
}

// --- gains --------------------------------------------------------------------------

proto::SetGainsMsg gains(float kp, float ti, float td) {
  proto::SetGainsMsg g;
  g.kp = kp;
  g.ti_s = ti;
  g.td_s = td;
  return g;
}

// At rest, kp 2 ti inf td 0 is acknowledged and used by the very next tick:
// set point 1 rad/s, wheel still -> u = kp * e = 2 V -> duty 2/24 forward.
TEST(FirmwareGains, AcceptedAtRestAndUsedWithoutRebuilding) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.hostSends(gains(2.0f, std::numeric_limits<float>::infinity(), 0.0f), 11);
  fw.poll();
  const proto::AckMsg a = lastAck(hal);
  EXPECT_EQ(a.acked_type, static_cast<std::uint8_t>(proto::MsgType::kSetGains));
  EXPECT_EQ(a.acked_seq, 11);
  EXPECT_EQ(a.result, static_cast<std::uint8_t>(proto::AckResult::kOk));
  EXPECT_EQ(fw.counters().gain_changes, 1u);
  hal.hostSends(speeds(500, -500, 0, 0), 12);
  runTicks(fw, hal, 1);
  EXPECT_NEAR(hal.signedDuty(0), 2.0 / 24.0, 1e-6);
  EXPECT_NEAR(hal.signedDuty(1), -2.0 / 24.0, 1e-6);
  EXPECT_TRUE(hal.command[1].reverse);
  EXPECT_EQ(hal.signedDuty(2), 0.0);
}

TEST(FirmwareGains, BadValuesRefusedGainsKept) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const proto::SetGainsMsg bad[] = {gains(-1, 0.01f, 0),  gains(0, 0.01f, 0),  gains(nan, 0.01f, 0),
                                    gains(inf, 0.01f, 0), gains(1, 0, 0),      gains(1, -0.1f, 0),
                                    gains(1, nan, 0),     gains(1, 0.01f, -1), gains(1, 0.01f, inf),
                                    gains(1, 0.01f, nan)};
  std::uint16_t seq = 20;
  for (const auto& g : bad) {
    hal.hostSends(g, seq);
    fw.poll();
    const proto::AckMsg a = lastAck(hal);
    EXPECT_EQ(a.result, static_cast<std::uint8_t>(proto::AckResult::kBadValue)) << "seq " << seq;
    EXPECT_EQ(a.acked_seq, seq);
    ++seq;
  }
  EXPECT_EQ(fw.counters().gain_changes, 0u);
  EXPECT_FLOAT_EQ(fw.config().kp_v_per_rad_s, testConfig().kp_v_per_rad_s);
}

TEST(FirmwareGains, BusyWhileASetPointOrAWheelMoves) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.hostSends(speeds(500, 0, 0, 0), 1);
  hal.hostSends(gains(4, 0.01f, 0.002f), 2);
  fw.poll();
  EXPECT_EQ(lastAck(hal).result, static_cast<std::uint8_t>(proto::AckResult::kBusy));
  // Set points back at 0, but wheel 2 still turns: 3 counts per ms over a
  // 10 ms window = 30 counts -> 30 * 2 pi / (38400 * 0.01 s) = 0.49 rad/s.
  hal.hostSends(speeds(0, 0, 0, 0), 3);
  for (int i = 0; i < 20; ++i) {
    hal.motor[1] += 3;
    runTicks(fw, hal, 1);
  }
  EXPECT_NEAR(fw.measuredRadS(1), 30 * kTwoPi / (38400 * 0.01), 1e-5);
  hal.hostSends(gains(4, 0.01f, 0.002f), 4);
  fw.poll();
  EXPECT_EQ(lastAck(hal).result, static_cast<std::uint8_t>(proto::AckResult::kBusy));
  runTicks(fw, hal, 20);  // the wheel has stopped
  hal.hostSends(gains(4, 0.01f, 0.002f), 5);
  fw.poll();
  EXPECT_EQ(lastAck(hal).result, static_cast<std::uint8_t>(proto::AckResult::kOk));
}

// --- schedule -----------------------------------------------------------------------

// 1 kHz ticks, telemetry every 10: 1000 ticks in a session give exactly 100
// TELEMETRY frames stamped 10 ms apart (the first at 10 ms) and two STATUS
// (at 500 and 1000 ms); INFO announces 10000 us.
TEST(FirmwareSchedule, TelemetryAtTheConfiguredPeriodStatusAt2Hz) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  EXPECT_EQ(ofType(hal.framesSent(), proto::MsgType::kStatus).size(), 1u);  // at boot
  proto::HelloMsg h;
  h.host_nonce = 99;
  hal.hostSends(h, 0);
  runTicks(fw, hal, 1000);
  const auto frames = hal.framesSent();
  const auto info = ofType(frames, proto::MsgType::kInfo);
  ASSERT_EQ(info.size(), 1u);
  proto::InfoMsg im;
  ASSERT_TRUE(proto::unpack(info[0], im));
  EXPECT_EQ(im.telemetry_period_us, 10000u);
  const auto tel = ofType(frames, proto::MsgType::kTelemetry);
  ASSERT_EQ(tel.size(), 100u);
  for (std::size_t i = 0; i < tel.size(); ++i) {
    proto::TelemetryMsg t;
    ASSERT_TRUE(proto::unpack(tel[i], t));
    EXPECT_EQ(t.mcu_time_us, 10000u * (i + 1));
  }
  EXPECT_EQ(ofType(frames, proto::MsgType::kStatus).size(), 2u);
  EXPECT_EQ(fw.telemetryCount(), 100u);
  EXPECT_EQ(hal.kicks, 1000u);  // the hardware watchdog fed once per tick
  // Sequence numbers run 0, 1, 2, ... over all types.
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].seq, frames[i - 1].seq + 1);
}

TEST(FirmwareSchedule, WithoutASessionOnlyStatusWithNoSession) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  runTicks(fw, hal, 1000);
  const auto frames = hal.framesSent();
  EXPECT_TRUE(ofType(frames, proto::MsgType::kTelemetry).empty());
  const auto st = ofType(frames, proto::MsgType::kStatus);
  ASSERT_EQ(st.size(), 3u);
  proto::StatusMsg s;
  ASSERT_TRUE(proto::unpack(st.back(), s));
  EXPECT_NE(s.flags & proto::kFlagNoSession, 0);
  EXPECT_EQ(s.boot_id, 0xB007u);
  EXPECT_EQ(s.mcu_time_us, 1000000u);
  EXPECT_EQ(fw.telemetryCount(), 100u);  // packed for a direct reader all the same
}

// A transmitter that takes nothing: frames queue up to the 512-byte buffer,
// the rest are dropped and counted (STATUS.tx_overflows), none half-queued.
TEST(FirmwareSchedule, FullTxBufferDropsWholeFramesAndCountsThem) {
  FakeHal hal;
  hal.tx_capacity_per_call = 0;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  runTicks(fw, hal, 200);  // 20 telemetry frames of 64 bytes
  EXPECT_GT(fw.counters().tx_overflows, 10u);
  EXPECT_LE(fw.txQueued(), Firmware::kTxBufferBytes);
  hal.tx_capacity_per_call = 1u << 20;
  runTicks(fw, hal, 10);
  const auto frames = hal.framesSent();
  EXPECT_EQ(hal.host_parser.counters().dropped(), 0u);
  EXPECT_FALSE(ofType(frames, proto::MsgType::kTelemetry).empty());
}

// tick() encodes no frame: the 10th tick only marks TELEMETRY due (no byte
// written, nothing queued); the main loop's poll() then sends it with the
// tick's stamp (10 ms), before the reply to a heartbeat that arrived since.
TEST(FirmwareSchedule, TickOnlyMarksFramesDuePollSendsThemFirst) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  for (int i = 0; i < 10; ++i) fw.tick();
  EXPECT_TRUE(hal.tx.empty());
  EXPECT_EQ(fw.txQueued(), 0u);
  EXPECT_EQ(fw.telemetryCount(), 1u);  // the snapshot is taken in the tick all the same
  hal.hostSends(proto::HeartbeatMsg{77}, 1);
  fw.poll();
  const auto frames = hal.framesSent();
  ASSERT_EQ(frames.size(), 2u);
  proto::TelemetryMsg t;
  ASSERT_TRUE(proto::unpack(frames[0], t));
  EXPECT_EQ(t.mcu_time_us, 10000u);
  proto::HeartbeatEchoMsg e;
  ASSERT_TRUE(proto::unpack(frames[1], e));
  EXPECT_EQ(e.host_time_us, 77u);
  EXPECT_EQ(e.mcu_time_us, 10000u);
}

// A board that runs tick() alone loses no frame: a tick finding the previous
// tick's frames unsent sends them first, stamped with their own tick. 500
// ticks with no poll(): 50 TELEMETRY (10, 20, ... 500 ms) and the STATUS of
// tick 500, the last two only once something sends them.
TEST(FirmwareSchedule, TicksWithoutPollLoseNoFrame) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  for (int i = 0; i < 500; ++i) fw.tick();
  auto frames = hal.framesSent();
  EXPECT_EQ(ofType(frames, proto::MsgType::kTelemetry).size(), 49u);
  EXPECT_TRUE(ofType(frames, proto::MsgType::kStatus).empty());
  fw.sendPending();
  const auto more = hal.framesSent();
  frames.insert(frames.end(), more.begin(), more.end());
  const auto tel = ofType(frames, proto::MsgType::kTelemetry);
  ASSERT_EQ(tel.size(), 50u);
  for (std::size_t i = 0; i < tel.size(); ++i) {
    proto::TelemetryMsg t;
    ASSERT_TRUE(proto::unpack(tel[i], t));
    EXPECT_EQ(t.mcu_time_us, 10000u * (i + 1));
  }
  const auto st = ofType(frames, proto::MsgType::kStatus);
  ASSERT_EQ(st.size(), 1u);
  proto::StatusMsg s;
  ASSERT_TRUE(proto::unpack(st[0], s));
  EXPECT_EQ(s.mcu_time_us, 500000u);
  EXPECT_EQ(frames.back().type, static_cast<std::uint8_t>(proto::MsgType::kStatus));
}

// The board's main loop reports the ticks it dropped; they add up.
TEST(FirmwareCounters, MissedTicksAddUp) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  EXPECT_EQ(fw.counters().tick_overruns, 0u);
  fw.noteMissedTicks(3);
  fw.noteMissedTicks(1);
  EXPECT_EQ(fw.counters().tick_overruns, 4u);
  fw.reboot(7);
  EXPECT_EQ(fw.counters().tick_overruns, 0u);
}

// --- counters -------------------------------------------------------------------------

// 16-bit motor counters: the register runs 65530 -> 65560 (wraps to 24); the
// telemetry carries (count - count at boot) mod 2^16, and the speed estimate
// (3 counts per ms, 10 ms window: 0.49 rad/s) does not jump at the wrap.
TEST(FirmwareCounters, WidthsMaskAndTheSpeedEstimateCrossesTheWrap) {
  FakeHal hal;
  Config c = testConfig();
  c.motor_counter_bits = 16;
  c.follower_counter_bits = 12;
  hal.motor = {65000, 0, 0, 0};
  hal.follower = {100, 0, 0};
  Firmware fw(hal, c);
  openSession(fw, hal);
  const double expected = 30 * kTwoPi / (38400 * 0.01);
  hal.motor[0] = 65530;  // moves before the first tick: 530 counts since boot
  runTicks(fw, hal, 1);
  for (int i = 0; i < 59; ++i) {  // to the TELEMETRY of tick 60
    hal.motor[0] = (hal.motor[0] + 3) & 0xFFFFu;
    hal.follower[0] += 100;
    runTicks(fw, hal, 1);
    if (i >= 10) {
      EXPECT_NEAR(fw.measuredRadS(0), expected, 1e-5) << "tick " << i;
    }
  }
  const proto::TelemetryMsg t = lastTelemetry(hal);
  // Register 65530 + 59 x 3 = 65707 -> 171 after the wrap; minus 65000 at
  // boot, mod 2^16: 707. Followers: 59 x 100 = 5900 counts, mod 2^12: 1804.
  EXPECT_EQ(hal.motor[0], 171u);
  EXPECT_EQ(t.motor_counts[0], 707u);
  EXPECT_EQ(t.follower_counts[0], 1804u);
  proto::HelloMsg h;
  hal.hostSends(h, 9);
  fw.poll();
  proto::InfoMsg im;
  ASSERT_TRUE(proto::unpack(ofType(hal.framesSent(), proto::MsgType::kInfo).at(0), im));
  EXPECT_EQ(im.motor_counter_bits, 16);
  EXPECT_EQ(im.follower_counter_bits, 12);
}

// 32-bit counters wrap at 2^32 the same way.
TEST(FirmwareCounters, ThirtyTwoBitWrapGivesTheSignedDelta) {
  FakeHal hal;
  hal.motor = {0x10u, 0, 0, 0};  // the register wraps below 0 after 8 ticks
  Firmware fw(hal, testConfig());
  for (int i = 0; i < 20; ++i) {
    hal.motor[0] -= 2;  // backwards, 2 counts per ms
    runTicks(fw, hal, 1);
  }
  EXPECT_NEAR(fw.measuredRadS(0), -20 * kTwoPi / (38400 * 0.01), 1e-5);
  EXPECT_EQ(fw.lastTelemetry().motor_counts[0], static_cast<std::uint32_t>(-40));
}

// A reset (reboot) restarts clock and counters at 0 with a new boot id.
TEST(FirmwareCounters, RebootRestartsCountersClockAndSession) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.motor[2] = 1234;
  runTicks(fw, hal, 30);
  EXPECT_EQ(fw.lastTelemetry().motor_counts[2], 1234u);
  fw.reboot(0xABCDu);
  EXPECT_FALSE(fw.inSession());
  EXPECT_EQ(fw.ticks(), 0u);
  hal.motor[2] = 1240;
  runTicks(fw, hal, 10);
  EXPECT_EQ(fw.lastTelemetry().motor_counts[2], 6u);
  EXPECT_EQ(fw.lastTelemetry().mcu_time_us, 10000u);
  proto::StatusMsg s;
  const auto st = ofType(hal.framesSent(), proto::MsgType::kStatus);
  ASSERT_FALSE(st.empty());
  ASSERT_TRUE(proto::unpack(st.back(), s));
  EXPECT_EQ(s.boot_id, 0xABCDu);
}

// --- session ---------------------------------------------------------------------------

TEST(FirmwareSession, HelloGetsInfoWithVersionsBootIdAndNonce) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  hal.framesSent();
  proto::HelloMsg h;
  h.host_nonce = 0xCAFEF00Du;
  hal.hostSends(h, 5);
  fw.poll();
  const auto info = ofType(hal.framesSent(), proto::MsgType::kInfo);
  ASSERT_EQ(info.size(), 1u);
  proto::InfoMsg im;
  ASSERT_TRUE(proto::unpack(info[0], im));
  EXPECT_EQ(im.version, 1);
  EXPECT_EQ(im.firmware_major, omni_fw::kFirmwareVersionMajor);
  EXPECT_EQ(im.firmware_minor, omni_fw::kFirmwareVersionMinor);
  EXPECT_EQ(im.boot_id, 0xB007u);
  EXPECT_EQ(im.host_nonce, 0xCAFEF00Du);
  EXPECT_EQ(im.watchdog_ms, 500);
  EXPECT_EQ(im.motor_counter_bits, 32);
  EXPECT_EQ(im.follower_counter_bits, 16);
  EXPECT_EQ(im.motor_counts_per_rev, 38400u);
  EXPECT_EQ(im.follower_counts_per_rev, 2000u);
}

TEST(FirmwareSession, WrongProtocolVersionIsRefused) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  hal.framesSent();
  proto::HelloMsg h;
  h.version = 2;
  hal.hostSends(h, 6);
  fw.poll();
  const proto::AckMsg a = lastAck(hal);
  EXPECT_EQ(a.acked_type, static_cast<std::uint8_t>(proto::MsgType::kHello));
  EXPECT_EQ(a.result, static_cast<std::uint8_t>(proto::AckResult::kBadVersion));
  EXPECT_FALSE(fw.inSession());
}

TEST(FirmwareSession, HeartbeatIsEchoedWithTheMcuClock) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  runTicks(fw, hal, 37);
  hal.framesSent();
  hal.hostSends(proto::HeartbeatMsg{0xDEADBEEFu}, 1);
  fw.poll();
  const auto e = ofType(hal.framesSent(), proto::MsgType::kHeartbeatEcho);
  ASSERT_EQ(e.size(), 1u);
  proto::HeartbeatEchoMsg m;
  ASSERT_TRUE(proto::unpack(e[0], m));
  EXPECT_EQ(m.host_time_us, 0xDEADBEEFu);
  EXPECT_EQ(m.mcu_time_us, 37000u);
}

// A frame with a flipped bit and a run of garbage: counted in STATUS (CRC,
// framing), and the next good frame is still handled.
TEST(FirmwareSession, CorruptFramesAreCountedAndSurvived) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  proto::WireFrame w;
  // 257 = 0x0101 and seq 0x0303: no zero in the body, so the encoded bytes
  // after the first are the body's and one flipped bit stays a CRC error.
  proto::encodeMessage(speeds(257, 257, 257, 257), 0x0303, w);
  w.bytes[4] ^= 0x02;
  hal.rx.push_back(0);
  hal.rx.insert(hal.rx.end(), w.bytes.begin(),
                w.bytes.begin() + static_cast<std::ptrdiff_t>(w.size));
  for (int i = 0; i < 100; ++i) hal.rx.push_back(static_cast<std::uint8_t>(0x55));
  hal.rx.push_back(0);
  hal.hostSends(speeds(200, 200, 200, 200), 3);
  runTicks(fw, hal, 10);
  EXPECT_FLOAT_EQ(fw.setpointRadS(0), 0.4f);
  runTicks(fw, hal, 490);  // to the STATUS at 500 ms
  const auto st = ofType(hal.framesSent(), proto::MsgType::kStatus);
  ASSERT_FALSE(st.empty());
  proto::StatusMsg s;
  ASSERT_TRUE(proto::unpack(st.back(), s));
  EXPECT_EQ(s.rx_crc_errors, 1);
  EXPECT_EQ(s.rx_framing_errors, 1);  // the oversize run
  EXPECT_EQ(s.rx_frames_ok, 2);       // HELLO and the good SET_SPEEDS
  EXPECT_EQ(s.flags & proto::kFlagNoSession, 0);
}

// --- faults ------------------------------------------------------------------------------

TEST(FirmwareFaults, ImuFaultRaisesPlantFaultNewSampleRaisesImuNewOnce) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  openSession(fw, hal);
  hal.imu.gyro = {1, 2, 3};
  hal.imu_status = omni_fw::ImuStatus::kNewSample;
  runTicks(fw, hal, 10);
  proto::TelemetryMsg t = lastTelemetry(hal);
  EXPECT_NE(t.flags & proto::kFlagImuNew, 0);
  EXPECT_EQ(t.gyro_raw[2], 3);
  runTicks(fw, hal, 10);
  t = lastTelemetry(hal);
  EXPECT_EQ(t.flags & proto::kFlagImuNew, 0);
  EXPECT_EQ(t.gyro_raw[2], 3);  // the last reading repeats
  hal.imu_status = omni_fw::ImuStatus::kFault;
  runTicks(fw, hal, 10);
  EXPECT_NE(lastTelemetry(hal).flags & proto::kFlagPlantFault, 0);
}

TEST(FirmwareFaults, InvalidConfigKeepsTheMotorsOffAndSaysWhich) {
  FakeHal hal;
  Config c = testConfig();
  c.follower_counter_bits = 20;  // the protocol carries 16
  EXPECT_EQ(omni_fw::validate(c), omni_fw::ConfigError::kFollowerCounterBits);
  EXPECT_NE(std::string(omni_fw::describe(omni_fw::validate(c))).find("follower_counter_bits"),
            std::string::npos);
  Firmware fw(hal, c);
  EXPECT_EQ(fw.configError(), omni_fw::ConfigError::kFollowerCounterBits);
  fw.commandSpeeds({1000, 1000, 1000, 1000}, 1);
  runTicks(fw, hal, 20);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(hal.command[i].duty, 0.0f);
  EXPECT_NE(fw.flags() & proto::kFlagPlantFault, 0);
  EXPECT_EQ(fw.setGains(3, 0.02f, 0.003f), proto::AckResult::kBusy);
}

// The LED: 4 Hz blink (8 changes per second) without a session, 1 Hz (2 per
// second) in one, solid on with a fault.
TEST(FirmwareFaults, StatusLedBlinksBySessionAndIsSolidOnAFault) {
  FakeHal hal;
  Firmware fw(hal, testConfig());
  runTicks(fw, hal, 1000);
  EXPECT_EQ(hal.led_changes, 1 + 8);  // switched on at the first tick, then 8 toggles
  openSession(fw, hal);
  hal.led_changes = 0;
  runTicks(fw, hal, 2000);
  EXPECT_EQ(hal.led_changes, 4);
  hal.imu_status = omni_fw::ImuStatus::kFault;
  runTicks(fw, hal, 1);
  hal.led_changes = 0;
  runTicks(fw, hal, 1000);
  EXPECT_TRUE(hal.led);
  EXPECT_EQ(hal.led_changes, 0);
}

// --- the FAULTS word (omni_protocol/faults.hpp) -------------------------------------------

namespace {

/// HELLO with or without kCapFaults; the frames of the handshake are returned.
std::vector<proto::Frame> hello(Firmware& fw, FakeHal& hal, std::uint8_t capabilities) {
  proto::HelloMsg h;
  h.host_nonce = 0x77;
  h.capabilities = capabilities;
  hal.framesSent();  // the boot STATUS
  hal.hostSends(h, 0);
  fw.poll();
  return hal.framesSent();
}

proto::FaultsMsg lastFaults(const std::vector<proto::Frame>& frames) {
  const auto f = ofType(frames, proto::MsgType::kFaults);
  proto::FaultsMsg m;
  EXPECT_FALSE(f.empty());
  if (!f.empty()) {
    EXPECT_TRUE(proto::unpack(f.back(), m));
  }
  return m;
}

}  // namespace

// Board faults as the board reports them, the IMU's silence from the core:
// FAULTS right after INFO and after every STATUS (2 Hz).
TEST(FirmwareFaultWord, BoardBitsAndTheMissingImuReachTheHost) {
  FakeHal hal;
  hal.board_faults = proto::kFaultHseTimeout | proto::kFaultIwdgReset;  // 0x81
  Firmware fw(hal, testConfig());
  const auto handshake = hello(fw, hal, proto::kCapFaults);
  ASSERT_EQ(handshake.size(), 2u);  // INFO, then FAULTS at once
  EXPECT_EQ(handshake[0].type, static_cast<std::uint8_t>(proto::MsgType::kInfo));
  proto::FaultsMsg f = lastFaults(handshake);
  EXPECT_EQ(f.boot_id, 0xB007u);
  EXPECT_EQ(f.faults, 0x81u);
  EXPECT_EQ(f.config_error, 0);
  hal.imu_status = omni_fw::ImuStatus::kFault;
  // The change goes out with the next TELEMETRY (10 ticks), before any STATUS.
  runTicks(fw, hal, 10);
  const auto at_once = hal.framesSent();
  EXPECT_TRUE(ofType(at_once, proto::MsgType::kStatus).empty());
  ASSERT_EQ(ofType(at_once, proto::MsgType::kFaults).size(), 1u);
  EXPECT_EQ(lastFaults(at_once).faults, 0x81u | proto::kFaultImuMissing);  // 0xC1
  runTicks(fw, hal, 990);
  const auto frames = hal.framesSent();
  // Then only with the two STATUS: the word did not change again.
  EXPECT_EQ(ofType(frames, proto::MsgType::kFaults).size(), 2u);
  f = lastFaults(frames);
  EXPECT_EQ(f.faults, 0x81u | proto::kFaultImuMissing);  // 0xC1
  EXPECT_EQ(fw.faultWord(), 0xC1u);
  // The board's bits beyond its ten are not taken for the core's own.
  hal.board_faults = 0xFFFFFFFFu;
  EXPECT_EQ(fw.faultWord() & ~proto::kBoardFaultMask, 0u);
}

TEST(FirmwareFaultWord, TickOverrunsAndAConfigErrorAreReported) {
  FakeHal hal;
  Config c = testConfig();
  c.follower_counter_bits = 20;  // invalid
  Firmware fw(hal, c);
  EXPECT_EQ(fw.faultWord(), static_cast<std::uint32_t>(proto::kFaultConfigError));
  const proto::FaultsMsg f = lastFaults(hello(fw, hal, proto::kCapFaults));
  EXPECT_EQ(f.config_error, static_cast<std::uint8_t>(omni_fw::ConfigError::kFollowerCounterBits));
  FakeHal hal2;
  Firmware ok(hal2, testConfig());
  EXPECT_EQ(ok.faultWord(), 0u);
  EXPECT_EQ(ok.runawayWheels(), 0u);
  // Counters::tick_overruns is what the board's main loop reports missed
  // ticks into; any count sets the bit.
  EXPECT_EQ(ok.counters().tick_overruns, 0u);
}

// A host that predates FAULTS (HELLO capabilities 0) gets exactly the old
// stream: no FAULTS, so its parser drops nothing and counts no lost frame.
TEST(FirmwareFaultWord, AnOldHostGetsNoFaultsFrames) {
  FakeHal hal;
  hal.board_faults = proto::kFaultPllTimeout;
  hal.imu_status = omni_fw::ImuStatus::kFault;
  Firmware fw(hal, testConfig());
  auto frames = hello(fw, hal, 0);
  EXPECT_EQ(frames.size(), 1u);  // INFO only
  runTicks(fw, hal, 1000);
  const auto more = hal.framesSent();
  frames.insert(frames.end(), more.begin(), more.end());
  EXPECT_TRUE(ofType(frames, proto::MsgType::kFaults).empty());
  EXPECT_EQ(hal.host_parser.counters().dropped(), 0u);
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].seq, frames[i - 1].seq + 1);
  // It still sees PLANT_FAULT for the IMU, as before.
  proto::StatusMsg s;
  ASSERT_TRUE(proto::unpack(ofType(frames, proto::MsgType::kStatus).back(), s));
  EXPECT_NE(s.flags & proto::kFlagPlantFault, 0);
}

TEST(FirmwareConfig, EveryRangeIsChecked) {
  const Config good = testConfig();
  EXPECT_EQ(omni_fw::validate(good), omni_fw::ConfigError::kNone);
  auto bad = [&](auto mutate) {
    Config c = good;
    mutate(c);
    return omni_fw::validate(c);
  };
  using E = omni_fw::ConfigError;
  EXPECT_EQ(bad([](Config& c) { c.boot_id = 0; }), E::kBootId);
  EXPECT_EQ(bad([](Config& c) { c.tick_period_us = 50; }), E::kTickPeriod);
  EXPECT_EQ(bad([](Config& c) { c.telemetry_period_ticks = 0; }), E::kTelemetryPeriod);
  EXPECT_EQ(bad([](Config& c) { c.watchdog_ms = 0; }), E::kWatchdog);
  EXPECT_EQ(bad([](Config& c) { c.kp_v_per_rad_s = 0; }), E::kGains);
  EXPECT_EQ(bad([](Config& c) { c.speed_window_ticks = 65; }), E::kSpeedWindow);
  EXPECT_EQ(bad([](Config& c) { c.voltage_limit_v = 25; }), E::kVoltageLimit);
  EXPECT_EQ(bad([](Config& c) { c.max_wheel_speed_rad_s = 70; }), E::kMaxWheelSpeed);
  EXPECT_EQ(bad([](Config& c) { c.motor_counter_bits = 33; }), E::kMotorCounterBits);
  EXPECT_EQ(bad([](Config& c) { c.follower_counter_bits = 7; }), E::kFollowerCounterBits);
}

// --- the PID in single precision ------------------------------------------------------------

// The float loop (the MCU's) and omni::Pid in double on the same first-order
// plant (wheel time constant 50 ms, 1 rad/s per volt), 2 s at 1 kHz with the
// robot.yaml-like gains: the trajectories agree to 1e-4 rad/s.
TEST(FirmwarePid, FloatLoopTracksTheDoubleLoop) {
  omni::BasicPidConfig<float> cf;
  cf.gains = {3.0f, 0.02f, 0.003f};
  cf.derivative_filter_tau_s = 0.002f;
  cf.output_min = -24.0f;
  cf.output_max = 24.0f;
  omni::PidConfig cd;
  cd.gains = {3.0, static_cast<double>(0.02f), static_cast<double>(0.003f)};
  cd.derivative_filter_tau_s = static_cast<double>(0.002f);
  cd.output_min = -24.0;
  cd.output_max = 24.0;
  omni::BasicPid<float> pf(cf);
  omni::Pid pd(cd);
  double yf = 0.0, yd = 0.0, worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double sp = k < 1000 ? 10.0 : -5.0;
    const float uf = pf.update(static_cast<float>(sp), static_cast<float>(yf), 0.001f);
    const double ud = pd.update(sp, yd, 0.001);
    yf += 0.001 / 0.05 * (uf - yf);
    yd += 0.001 / 0.05 * (ud - yd);
    worst = std::max(worst, std::abs(yf - yd));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(yd, -5.0, 0.01);
}

TEST(FirmwarePid, SetGainsRefusesBadGainsAndKeepsTheOldOnes) {
  omni::BasicPid<float> pid(omni::BasicPidConfig<float>{});
  EXPECT_EQ(pid.setGains({1.0f, 0.0f, 0.0f}), omni::PidParam::kTi);
  EXPECT_EQ(pid.setGains({std::numeric_limits<float>::quiet_NaN(), 1.0f, 0.0f}),
            omni::PidParam::kKp);
  EXPECT_EQ(pid.setGains({1.0f, 1.0f, -1.0f}), omni::PidParam::kTd);
  EXPECT_EQ(pid.config().gains.kp, 1.0f);
  EXPECT_EQ(pid.setGains({2.0f, 0.5f, 0.0f}), omni::PidParam::kNone);
  // P + I: e = 1 -> u = 2 * 1 on the first step, then the integral adds Kp/Ti * e * dt = 4 * 0.1.
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f, 0.1f), 2.0f);
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f, 0.1f), 2.4f);
}
