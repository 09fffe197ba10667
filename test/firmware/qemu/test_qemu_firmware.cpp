// The real firmware image (firmware/build/omni_firmware.elf) booted in QEMU's
// netduinoplus2 (STM32F405), driven over USART1 on a pty with protocol v1.
// Every rate and delay is judged on the MCU's clock (mcu_time_us); host-time
// bounds are only generous time-outs (2 shared cores, QEMU may be descheduled).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "qemu_firmware.hpp"

using namespace omni_fw_test;

namespace {

using omni_test::jsonNumber;

/// Runs `cmd`: its output (stdout and stderr), its exit code in `exit_code`.
std::string runCommand(const std::string& cmd, int& exit_code) {
  omni_test::CommandResult r = omni_test::run(cmd);
  exit_code = r.exit_code;
  return r.output;
}

/// TELEMETRY frames received so far, in order.
std::vector<ps::TelemetryMsg> telemetry(McuClient& c) {
  std::vector<ps::TelemetryMsg> out;
  for (const auto& r : c.frames()) {
    ps::TelemetryMsg t;
    if (ps::unpack(r.frame, t)) out.push_back(t);
  }
  return out;
}

/// Waits for the next STATUS (every 0.5 s of MCU time).
bool nextStatus(McuClient& c, ps::StatusMsg& s, double timeout_s = 10.0) {
  return c.waitFor(timeout_s, [&](const ps::Frame& f) { return ps::unpack(f, s); });
}

}  // namespace

// QEMU has no MPU-9250: the image reports imu_missing in FAULTS, and the
// probe calls the link unhealthy (exit 7) naming it, with every field of a
// working link all the same.
TEST(QemuFirmware, HandshakeReportsVersionsAndTheProbeNamesTheMissingImu) {
  QemuFirmware qemu;
  int rc = -1;
  const std::string json =
      runCommand(std::string(OMNI_CLI_PATH) + " probe --json --seconds 2 --port " + qemu.pty(), rc);
  ASSERT_EQ(rc, 7) << json;
  EXPECT_NE(json.find("\"healthy\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"imu_missing\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"PLANT_FAULT\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"mcu_counters\": {\"rx_frames_ok\""), std::string::npos) << json;
  EXPECT_EQ(jsonNumber(json, "protocol_version"), 1) << json;
  EXPECT_NE(json.find("\"firmware_version\": \"1.0\""), std::string::npos) << json;
  EXPECT_GT(jsonNumber(json, "boot_id"), 0) << json;
  EXPECT_NEAR(jsonNumber(json, "telemetry_hz"), 100.0, 2.0) << json;
  EXPECT_EQ(jsonNumber(json, "watchdog_ms"), 500) << json;
  EXPECT_EQ(jsonNumber(json, "crc_errors"), 0) << json;
  EXPECT_EQ(jsonNumber(json, "frames_lost"), 0) << json;
  EXPECT_EQ(jsonNumber(json, "tick_overruns"), 0) << json;  // the main loop kept every tick
  EXPECT_GT(jsonNumber(json, "frames_ok"), 10)
      << json;  // ~200 in 2 s at full speed; QEMU may run slower
  EXPECT_GE(jsonNumber(json, "heartbeat_rtt_ms_p99"), jsonNumber(json, "heartbeat_rtt_ms_p50"))
      << json;

  // Our own handshake: INFO describes this board.
  McuClient c(qemu.pty());
  ps::InfoMsg info;
  ASSERT_TRUE(c.handshake(info));
  EXPECT_EQ(info.version, 1);
  EXPECT_EQ(info.firmware_major, 1);
  EXPECT_EQ(info.motor_counter_bits, 32);
  EXPECT_EQ(info.follower_counter_bits, 16);
  EXPECT_EQ(info.telemetry_period_us, 10000u);
  EXPECT_NE(info.boot_id, 0u);
}

TEST(QemuFirmware, BootIdDiffersBetweenBoots) {
  std::uint32_t ids[2] = {0, 0};
  for (auto& id : ids) {
    QemuFirmware qemu;
    McuClient c(qemu.pty());
    ps::InfoMsg info;
    ASSERT_TRUE(c.handshake(info));
    id = info.boot_id;
  }
  EXPECT_NE(ids[0], ids[1]);
}

TEST(QemuFirmware, TelemetryRateIsWithinTwoPercentOnTheMcuClock) {
  QemuFirmware qemu;
  McuClient c(qemu.pty());
  ps::InfoMsg info;
  ASSERT_TRUE(c.handshake(info));
  // 300 samples = 3 s of MCU time (longer in host time if QEMU is slowed down).
  std::size_t n = 0;
  ASSERT_TRUE(c.waitFor(60.0, [&](const ps::Frame& f) {
    ps::TelemetryMsg t;
    return ps::unpack(f, t) && ++n >= 300;
  }));
  const auto t = telemetry(c);
  ASSERT_GE(t.size(), 300u);
  const double span_s =
      static_cast<std::uint32_t>(t.back().mcu_time_us - t.front().mcu_time_us) * 1e-6;
  const double rate_hz = static_cast<double>(t.size() - 1) / span_s;
  std::printf("telemetry: %zu samples over %.3f s of MCU time: %.3f Hz\n", t.size(), span_s,
              rate_hz);
  EXPECT_NEAR(rate_hz, 1e6 / info.telemetry_period_us, 0.02 * 1e6 / info.telemetry_period_us);
  // And no sample is missing: consecutive stamps one period apart.
  int gaps = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    gaps += (t[i].mcu_time_us - t[i - 1].mcu_time_us) != info.telemetry_period_us;
  EXPECT_EQ(gaps, 0);
  EXPECT_EQ(c.counters().crc_errors, 0u);
}

TEST(QemuFirmware, SetGainsIsAcknowledgedAndABadValueIsRefused) {
  QemuFirmware qemu;
  McuClient c(qemu.pty());
  ps::InfoMsg info;
  ASSERT_TRUE(c.handshake(info));
  auto ackFor = [&](const ps::SetGainsMsg& g, ps::AckMsg& ack) {
    const std::uint16_t seq = c.send(g);
    return c.waitFor(10.0, [&](const ps::Frame& f) {
      return ps::unpack(f, ack) &&
             ack.acked_type == static_cast<std::uint8_t>(ps::MsgType::kSetGains) &&
             ack.acked_seq == seq;
    });
  };
  ps::AckMsg ack;
  ASSERT_TRUE(ackFor({2.0f, 0.05f, 0.001f}, ack));  // the wheels are at rest: accepted
  EXPECT_EQ(ack.result, static_cast<std::uint8_t>(ps::AckResult::kOk));
  ASSERT_TRUE(ackFor({-1.0f, 0.05f, 0.001f}, ack));  // negative Kp
  EXPECT_EQ(ack.result, static_cast<std::uint8_t>(ps::AckResult::kBadValue));
  ASSERT_TRUE(ackFor({2.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f}, ack));  // NaN Ti
  EXPECT_EQ(ack.result, static_cast<std::uint8_t>(ps::AckResult::kBadValue));
  ASSERT_TRUE(ackFor({2.0f, 0.0f, 0.0f}, ack));  // Ti = 0 (integral time must be > 0)
  EXPECT_EQ(ack.result, static_cast<std::uint8_t>(ps::AckResult::kBadValue));
}

TEST(QemuFirmware, WatchdogStopsTheMotors500msAfterTheLastSetSpeeds) {
  QemuFirmware qemu;
  McuClient c(qemu.pty());
  ps::InfoMsg info;
  ASSERT_TRUE(c.handshake(info));
  ps::SetSpeedsMsg sp;
  sp.speed_raw = {500, -500, 500, -500};  // 1 rad/s
  std::uint16_t last_seq = 0;
  for (int i = 0; i < 5; ++i) {
    last_seq = c.send(sp);
    c.waitFor(0.05, [](const ps::Frame&) { return false; });
  }
  // Until the first telemetry with WATCHDOG_STOP after the last set point...
  ASSERT_TRUE(c.waitFor(30.0, [&](const ps::Frame& f) {
    ps::TelemetryMsg t;
    return ps::unpack(f, t) && t.setpoint_seq == last_seq && (t.flags & ps::kFlagWatchdogStop) != 0;
  }));
  // ...then, over everything received: the first telemetry reporting the last
  // set point as applied, and the first with WATCHDOG_STOP after it.
  bool applied = false;
  std::uint32_t applied_us = 0, stop_us = 0;
  for (const ps::TelemetryMsg& t : telemetry(c)) {
    if (!applied && t.setpoint_seq == last_seq) {
      applied = true;
      applied_us = t.mcu_time_us;
      EXPECT_EQ(t.flags & ps::kFlagWatchdogStop, 0) << "set point applied, watchdog flag still up";
    }
    if (applied && (t.flags & ps::kFlagWatchdogStop) != 0) {
      stop_us = t.mcu_time_us;
      break;
    }
  }
  ASSERT_TRUE(applied);
  // The set point was applied at most one telemetry period before applied_us.
  const double delay_ms = static_cast<std::uint32_t>(stop_us - applied_us) / 1000.0;
  std::printf(
      "watchdog: WATCHDOG_STOP %.1f ms (MCU clock) after the first telemetry with the last set "
      "point\n",
      delay_ms);
  EXPECT_GE(delay_ms, info.watchdog_ms - 1.0 * info.telemetry_period_us / 1000.0 - 1.0);
  EXPECT_LE(delay_ms, info.watchdog_ms + 1.0 * info.telemetry_period_us / 1000.0 + 1.0);
  // The trip is counted in STATUS.
  ps::StatusMsg s;
  ASSERT_TRUE(nextStatus(c, s));
  EXPECT_GE(s.watchdog_trips, 1);
  EXPECT_NE(s.flags & ps::kFlagWatchdogStop, 0);
}

TEST(QemuFirmware, CorruptedFramesAreCountedAndTheLinkSurvives) {
  QemuFirmware qemu;
  McuClient c(qemu.pty());
  ps::InfoMsg info;
  ASSERT_TRUE(c.handshake(info));
  ps::StatusMsg before;
  ASSERT_TRUE(nextStatus(c, before));
  // 20 heartbeats with one payload bit flipped (CRC errors), then garbage
  // without a delimiter longer than any frame (oversize), then a delimiter.
  constexpr int kCorrupt = 20;
  for (int i = 0; i < kCorrupt; ++i) {
    ps::HeartbeatMsg hb{static_cast<std::uint32_t>(0x01010101u * (i + 1))};
    ps::WireFrame w;
    ps::encodeMessage(hb, static_cast<std::uint16_t>(1000 + i), w);
    w.bytes[4] ^= 0x80;  // payload byte 0 (i + 1 = 0x01..0x14) becomes 0x81..0x94: never a 0x00
    const std::uint8_t zero = 0;
    c.sendBytes(&zero, 1);
    c.sendBytes(w.bytes.data(), w.size);
  }
  std::uint8_t garbage[200];
  for (std::size_t i = 0; i < sizeof garbage; ++i)
    garbage[i] = static_cast<std::uint8_t>(0x80 | (i & 0x7F));
  c.sendBytes(garbage, sizeof garbage);
  const std::uint8_t zero = 0;
  c.sendBytes(&zero, 1);
  // A valid heartbeat after all that is echoed.
  ps::HeartbeatMsg hb{0xC0FFEEu};
  c.send(hb);
  ps::HeartbeatEchoMsg echo;
  ASSERT_TRUE(c.waitFor(10.0, [&](const ps::Frame& f) {
    return ps::unpack(f, echo) && echo.host_time_us == 0xC0FFEEu;
  }));
  // The MCU counted exactly the corrupted frames as CRC errors, and at least
  // one framing error for the oversize run; telemetry still flows.
  ps::StatusMsg after;
  ASSERT_TRUE(nextStatus(c, after));
  ASSERT_TRUE(
      nextStatus(c, after));  // the first may have been packed before the last bytes were read
  EXPECT_EQ(static_cast<std::uint16_t>(after.rx_crc_errors - before.rx_crc_errors), kCorrupt);
  EXPECT_GE(static_cast<std::uint16_t>(after.rx_framing_errors - before.rx_framing_errors), 1);
  EXPECT_EQ(after.boot_id, before.boot_id);  // no reset
  const std::size_t n_before = telemetry(c).size();
  std::size_t more = 0;
  EXPECT_TRUE(c.waitFor(10.0, [&](const ps::Frame& f) {
    ps::TelemetryMsg t;
    return ps::unpack(f, t) && ++more >= 10;
  }));
  EXPECT_GT(telemetry(c).size(), n_before);
}

TEST(QemuFirmware, AWrongProtocolVersionIsRefused) {
  QemuFirmware qemu;
  McuClient c(qemu.pty());
  ps::HelloMsg hello;
  hello.version = 2;
  hello.host_nonce = 0xBADBAD;
  // Retried like a host does (bytes sent while the MCU boots are lost).
  ps::AckMsg ack;
  bool got_info = false, got_ack = false;
  std::uint16_t seq = 0;
  for (int attempt = 0; attempt < 40 && !got_ack; ++attempt) {
    seq = c.send(hello);
    got_ack = c.waitFor(0.5, [&](const ps::Frame& f) {
      ps::InfoMsg info;
      if (ps::unpack(f, info) && info.host_nonce == hello.host_nonce) got_info = true;
      return ps::unpack(f, ack) &&
             ack.acked_type == static_cast<std::uint8_t>(ps::MsgType::kHello) &&
             ack.acked_seq == seq;
    });
  }
  ASSERT_TRUE(got_ack);
  EXPECT_FALSE(got_info);
  EXPECT_EQ(ack.result, static_cast<std::uint8_t>(ps::AckResult::kBadVersion));
  // No session: the MCU keeps sending STATUS with NO_SESSION, and no telemetry.
  ps::StatusMsg s;
  ASSERT_TRUE(nextStatus(c, s));
  EXPECT_NE(s.flags & ps::kFlagNoSession, 0);
  EXPECT_TRUE(telemetry(c).empty());
  // The probe says so, with its exit code for a version mismatch.
  int rc = -1;
  runCommand(std::string(OMNI_CLI_PATH) + " probe --hello-version 2 --seconds 0.5 --port " +
                 qemu.pty() + " 2>&1",
             rc);
  EXPECT_EQ(rc, 6);
}
