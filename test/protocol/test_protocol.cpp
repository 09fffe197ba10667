// Protocol primitives: CRC check value, COBS round trips, message layouts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

using namespace omni::protocol;

TEST(Crc16, CcittFalseCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc16Ccitt(reinterpret_cast<const std::uint8_t*>(s), 9), 0x29B1);
  EXPECT_EQ(crc16Ccitt(nullptr, 0), 0xFFFF);
}

TEST(Crc16, TableMatchesBitwiseDefinitionOnRandomFrames) {
  // Seeded: 2,000 random bodies of 0..300 bytes, random initial values; the
  // table-driven CRC must equal the bit-by-bit definition, and a flipped bit
  // anywhere must change it (CRC-16 detects every single-bit error).
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 300);
  std::vector<std::uint8_t> body;
  for (int k = 0; k < 2000; ++k) {
    body.resize(static_cast<std::size_t>(len(rng)));
    for (auto& b : body) b = static_cast<std::uint8_t>(byte(rng));
    const auto init = static_cast<std::uint16_t>(byte(rng) << 8 | byte(rng));
    const std::uint16_t crc = crc16Ccitt(body.data(), body.size(), init);
    ASSERT_EQ(crc, crc16CcittBitwise(body.data(), body.size(), init)) << "frame " << k;
    if (!body.empty()) {
      const std::size_t at = static_cast<std::size_t>(k) % body.size();
      body[at] ^= static_cast<std::uint8_t>(1u << (k % 8));
      EXPECT_NE(crc16Ccitt(body.data(), body.size(), init), crc) << "frame " << k;
    }
  }
}

TEST(Cobs, KnownVectors) {
  // Wikipedia's examples.
  struct V {
    std::vector<std::uint8_t> in, out;
  } v[] = {
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
  };
  for (const auto& c : v) {
    std::uint8_t enc[300], dec[300];
    const std::size_t n = cobsEncode(c.in.data(), c.in.size(), enc, sizeof enc);
    ASSERT_EQ(std::vector<std::uint8_t>(enc, enc + n), c.out);
    const std::size_t m = cobsDecode(enc, n, dec, sizeof dec);
    EXPECT_EQ(std::vector<std::uint8_t>(dec, dec + m), c.in);
  }
}

TEST(Cobs, RandomRoundTripsIncludingLongRuns) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t size = 1 + rng() % 600;
    std::vector<std::uint8_t> in(size);
    const bool sparse = trial % 2 == 0;  // long runs without zeros cross the 254-byte block limit
    for (auto& b : in)
      b = sparse ? static_cast<std::uint8_t>(1 + rng() % 255)
                 : static_cast<std::uint8_t>(rng() % 4);
    std::vector<std::uint8_t> enc(size + size / 254 + 1), dec(size);
    const std::size_t n = cobsEncode(in.data(), size, enc.data(), enc.size());
    ASSERT_GT(n, 0u);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NE(enc[i], 0) << "COBS output contains a zero";
    const std::size_t m = cobsDecode(enc.data(), n, dec.data(), dec.size());
    ASSERT_EQ(m, size);
    ASSERT_EQ(dec, in);
  }
}

TEST(Cobs, RejectsMalformedInput) {
  std::uint8_t out[16];
  const std::uint8_t zero_inside[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(cobsDecode(zero_inside, 3, out, sizeof out), 0u);
  const std::uint8_t runs_past_end[] = {0x05, 0x11, 0x22};
  EXPECT_EQ(cobsDecode(runs_past_end, 3, out, sizeof out), 0u);
  const std::uint8_t big[] = {0x05, 0x11, 0x22, 0x33, 0x44};
  EXPECT_EQ(cobsDecode(big, 5, out, 3), 0u);  // output capacity respected
  std::uint8_t small[2];
  EXPECT_EQ(cobsEncode(big, 5, small, sizeof small), 0u);
}

TEST(Protocol, PayloadSizesAndBudget) {
  EXPECT_EQ(payloadSize(0x42), 56u);
  EXPECT_EQ(payloadSize(0x00), 0u);
  EXPECT_EQ(payloadSize(0x7F), 0u);
  // Telemetry: 3 header + 56 + 2 CRC = 61, +1 COBS, +1 delimiter.
  EXPECT_EQ(wireSize(0x42), 63u);
  for (int t = 0; t < 256; ++t)
    EXPECT_LE(kHeaderSize + payloadSize(static_cast<std::uint8_t>(t)) + kCrcSize, kMaxBodySize);
}

TEST(Protocol, TelemetryRoundTripLittleEndian) {
  TelemetryMsg t;
  t.mcu_time_us = 0x01020304u;
  t.motor_counts = {0xFFFFFFFFu, 0x80000000u, 1u, 0x12345678u};
  t.follower_counts = {0xFFFF, 0, 0x8000};
  t.wheel_speed_raw = {-32767, 32767, 0, -1};
  t.accel_raw = {1, -2, 8192};
  t.gyro_raw = {-131, 131, 0};
  t.mag_raw = {253, 0, -153};
  t.flags = kFlagImuNew | kFlagWatchdogStop;
  t.setpoint_seq = 0xBEEF;
  WireFrame w;
  ASSERT_TRUE(encodeMessage(t, 0x1234, w));
  EXPECT_EQ(w.size, wireSize(0x42));
  EXPECT_EQ(w.bytes[w.size - 1], 0x00);
  FrameParser p;
  int n = 0;
  p.feed(w.bytes.data(), w.size, [&](const Frame& f) {
    ++n;
    EXPECT_EQ(f.type, 0x42);
    EXPECT_EQ(f.seq, 0x1234);
    EXPECT_EQ(f.payload[0], 0x04);  // little-endian mcu_time_us
    EXPECT_EQ(f.payload[3], 0x01);
    TelemetryMsg u;
    ASSERT_TRUE(unpack(f, u));
    EXPECT_EQ(u.mcu_time_us, t.mcu_time_us);
    EXPECT_EQ(u.motor_counts, t.motor_counts);
    EXPECT_EQ(u.follower_counts, t.follower_counts);
    EXPECT_EQ(u.wheel_speed_raw, t.wheel_speed_raw);
    EXPECT_EQ(u.accel_raw, t.accel_raw);
    EXPECT_EQ(u.gyro_raw, t.gyro_raw);
    EXPECT_EQ(u.mag_raw, t.mag_raw);
    EXPECT_EQ(u.flags, t.flags);
    EXPECT_EQ(u.setpoint_seq, t.setpoint_seq);
    InfoMsg wrong;
    EXPECT_FALSE(unpack(f, wrong));
  });
  EXPECT_EQ(n, 1);
}

TEST(Protocol, EveryMessageRoundTrips) {
  FrameParser p;
  auto roundTrip = [&](const auto& msg, auto decoded) {
    WireFrame w;
    EXPECT_TRUE(encodeMessage(msg, 7, w));
    bool ok = false;
    p.feed(w.bytes.data(), w.size, [&](const Frame& f) { ok = unpack(f, decoded); });
    EXPECT_TRUE(ok);
    return decoded;
  };
  HelloMsg h;
  h.host_nonce = 0xCAFEBABE;
  EXPECT_EQ(roundTrip(h, HelloMsg{}).host_nonce, 0xCAFEBABEu);
  SetSpeedsMsg sp;
  sp.speed_raw = {1, -2, 3, -4};
  EXPECT_EQ(roundTrip(sp, SetSpeedsMsg{}).speed_raw, sp.speed_raw);
  SetGainsMsg g;
  g.kp = 4.56f;
  g.ti_s = std::numeric_limits<float>::infinity();
  g.td_s = 0.0019f;
  const SetGainsMsg g2 = roundTrip(g, SetGainsMsg{});
  EXPECT_EQ(g2.kp, g.kp);
  EXPECT_TRUE(std::isinf(g2.ti_s));
  EXPECT_EQ(g2.td_s, g.td_s);
  InfoMsg im;
  im.motor_counts_per_rev = 38400;
  im.follower_counts_per_rev = 2000;
  im.boot_id = 0xDEADBEEF;
  im.telemetry_period_us = 6000;
  const InfoMsg im2 = roundTrip(im, InfoMsg{});
  EXPECT_EQ(im2.motor_counts_per_rev, 38400u);
  EXPECT_EQ(im2.boot_id, 0xDEADBEEFu);
  EXPECT_EQ(im2.telemetry_period_us, 6000u);
  StatusMsg sm;
  sm.tx_overflows = 9;
  sm.watchdog_trips = 3;
  EXPECT_EQ(roundTrip(sm, StatusMsg{}).tx_overflows, 9);
  HeartbeatEchoMsg e;
  e.host_time_us = 5;
  e.mcu_time_us = 6;
  EXPECT_EQ(roundTrip(e, HeartbeatEchoMsg{}).mcu_time_us, 6u);
  AckMsg a{0x03, 0x1234, 2};
  EXPECT_EQ(roundTrip(a, AckMsg{}).acked_seq, 0x1234);
  HeartbeatMsg hb;
  hb.host_time_us = 77;
  EXPECT_EQ(roundTrip(hb, HeartbeatMsg{}).host_time_us, 77u);
}

TEST(Protocol, FixedPointConversions) {
  EXPECT_EQ(speedToRaw(0.0), 0);
  EXPECT_EQ(speedToRaw(1.0), 500);
  EXPECT_EQ(speedToRaw(-20.9), -10450);
  EXPECT_EQ(speedToRaw(1e9), 32767);
  EXPECT_EQ(speedToRaw(-1e9), -32767);
  EXPECT_EQ(speedToRaw(std::nan("")), 0);
  EXPECT_EQ(speedToRaw(std::numeric_limits<double>::infinity()), 0);  // non-finite set point = stop
  EXPECT_NEAR(rawToSpeed(speedToRaw(12.3456)), 12.3456, kSpeedLsbRadS / 2);
  EXPECT_EQ(toRaw16(9.80665, kAccelLsbMs2), 8192);
  EXPECT_EQ(toRaw16(std::nan(""), kGyroLsbRadS), 0);
}

TEST(Protocol, EncodeRejectsWrongSizeOrType) {
  WireFrame w;
  std::uint8_t p[64] = {};
  EXPECT_FALSE(encodeFrame(0x42, 0, p, 55, w));
  EXPECT_FALSE(encodeFrame(0x00, 0, p, 0, w));
  EXPECT_TRUE(encodeFrame(0x42, 0, p, 56, w));
}

TEST(SequenceTracker, CountsGapsAndWraps) {
  SequenceTracker s;
  EXPECT_EQ(s.update(65534), 0u);
  EXPECT_EQ(s.update(65535), 0u);
  EXPECT_EQ(s.update(2), 2u);  // 0 and 1 lost across the wrap
  EXPECT_EQ(s.update(2), 0u);  // duplicate
  EXPECT_EQ(s.update(1), 0u);  // restart / older: not a loss
  EXPECT_EQ(s.lost(), 2u);
}
