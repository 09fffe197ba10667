// The plant-link messages of the processor-in-the-loop image
// (docs/firmware.md, "Processor in the loop"): byte layouts written out by
// hand, round trips, and the parser taking them from a byte stream.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

using namespace omni::protocol;

namespace {

template <class Msg>
std::vector<std::uint8_t> payloadOf(const Msg& m) {
  std::vector<std::uint8_t> p(payloadSize(static_cast<std::uint8_t>(typeOf(m))));
  pack(m, p.data());
  return p;
}

template <class Msg>
Frame frameOf(const Msg& m) {
  WireFrame w;
  EXPECT_TRUE(encodeMessage(m, 7, w));
  FrameParser parser;
  Frame out;
  EXPECT_EQ(parser.feed(w.bytes.data(), w.size, [&](const Frame& f) { out = f; }), 1u);
  return out;
}

}  // namespace

TEST(PlantLink, SizesAndTypesOutsideTheHostLinksOnes) {
  EXPECT_EQ(payloadSize(0x20), 12u);
  EXPECT_EQ(payloadSize(0x21), 19u);
  EXPECT_EQ(payloadSize(0x22), 20u);
  EXPECT_EQ(payloadSize(0x60), 20u);
  // A tick's sensors: 3 + 12 + 2 = 17 bytes of body, +1 COBS, +1 delimiter.
  EXPECT_EQ(wireSize(0x20), 19u);
  EXPECT_EQ(wireSize(0x21), 26u);
}

TEST(PlantLink, SensorsLayoutLittleEndianSignedDeltas) {
  PlantSensorsMsg m;
  m.tick_low = 0x07;
  m.motor_delta = {1, -1, 0x1234, -32768};
  m.follower_delta = {-1, 127, -128};
  const std::vector<std::uint8_t> want = {0x07, 0x01, 0x00, 0xFF, 0xFF, 0x34,
                                          0x12, 0x00, 0x80, 0xFF, 0x7F, 0x80};
  EXPECT_EQ(payloadOf(m), want);
  PlantSensorsMsg back;
  ASSERT_TRUE(unpack(frameOf(m), back));
  EXPECT_EQ(back.tick_low, 0x07);
  EXPECT_EQ(back.motor_delta, m.motor_delta);
  EXPECT_EQ(back.follower_delta, m.follower_delta);
}

TEST(PlantLink, DutiesLayoutTickThenFloats) {
  PlantDutiesMsg m;
  m.tick = 0x01020304u;
  m.duty = {1.0f, -0.5f, 0.0f, -1.0f};
  const std::vector<std::uint8_t> want = {0x04, 0x03, 0x02, 0x01, 0x00, 0x00, 0x80,
                                          0x3F, 0x00, 0x00, 0x00, 0xBF, 0x00, 0x00,
                                          0x00, 0x00, 0x00, 0x00, 0x80, 0xBF};
  EXPECT_EQ(payloadOf(m), want);
  PlantDutiesMsg back;
  ASSERT_TRUE(unpack(frameOf(m), back));
  EXPECT_EQ(back.tick, m.tick);
  EXPECT_EQ(back.duty, m.duty);
}

TEST(PlantLink, ImuAndConfigRoundTripAndAreNotEachOther) {
  PlantImuMsg imu;
  imu.tick_low = 200;
  imu.accel_raw = {1, -2, 8192};
  imu.gyro_raw = {-131, 131, 0};
  imu.mag_raw = {300, -300, 32767};
  PlantImuMsg imu_back;
  const Frame f = frameOf(imu);
  ASSERT_TRUE(unpack(f, imu_back));
  EXPECT_EQ(imu_back.tick_low, 200);
  EXPECT_EQ(imu_back.accel_raw, imu.accel_raw);
  EXPECT_EQ(imu_back.gyro_raw, imu.gyro_raw);
  EXPECT_EQ(imu_back.mag_raw, imu.mag_raw);
  PlantConfigMsg c;
  EXPECT_FALSE(unpack(f, c));
  c.kp_v_per_rad_s = 4.56f;
  c.ti_s = 0.0076f;
  c.td_s = 0.0019f;
  c.derivative_filter_tau_s = 0.001f;
  c.max_wheel_speed_rad_s = 32.9f;
  PlantConfigMsg c_back;
  ASSERT_TRUE(unpack(frameOf(c), c_back));
  EXPECT_EQ(c_back.kp_v_per_rad_s, 4.56f);
  EXPECT_EQ(c_back.ti_s, 0.0076f);
  EXPECT_EQ(c_back.td_s, 0.0019f);
  EXPECT_EQ(c_back.derivative_filter_tau_s, 0.001f);
  EXPECT_EQ(c_back.max_wheel_speed_rad_s, 32.9f);
  PlantSensorsMsg s;
  EXPECT_FALSE(unpack(frameOf(c), s));
}
