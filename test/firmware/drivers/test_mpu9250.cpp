// MPU-9250 + AK8963 driver against a fake register file: the init sequence,
// the protocol's scaling, and a sensor that does not answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fake_mpu9250.hpp"
#include "omni_core/angles.hpp"
#include "omni_fw/drivers/mpu9250.hpp"

using omni_fw::drivers::ImuRaw;
using omni_fw::drivers::ImuStatus;
using omni_fw::drivers::Mpu9250;
using omni_fw_test::FakeMpu9250;
namespace reg = omni_fw::drivers::mpu9250_reg;

namespace {
std::size_t indexOf(const FakeMpu9250& f, std::uint8_t r, std::uint8_t v) {
  const auto it = std::find(f.writes.begin(), f.writes.end(), std::make_pair(r, v));
  return it == f.writes.end() ? SIZE_MAX : static_cast<std::size_t>(it - f.writes.begin());
}
}  // namespace

TEST(Mpu9250, InitResetsThenConfiguresTheProtocolsFullScalesAndRate) {
  FakeMpu9250 f;
  Mpu9250 imu(f, 100);
  ASSERT_EQ(imu.init(), ImuStatus::kOk);
  EXPECT_FALSE(imu.fault());
  // H_RESET first, then the PLL clock, with the datasheet's 100 ms in between.
  ASSERT_GE(f.writes.size(), 2u);
  EXPECT_EQ(f.writes[0], std::make_pair(reg::kPwrMgmt1, std::uint8_t{0x80}));
  EXPECT_EQ(f.writes[1], std::make_pair(reg::kPwrMgmt1, std::uint8_t{0x01}));
  EXPECT_GE(f.delayed_ms, 100u);
  // FS_SEL 0 (+-250 deg/s), AFS_SEL 1 (+-4 g), 1 kHz / (1 + 9) = 100 Hz, DLPF 41 Hz.
  EXPECT_EQ(f.reg(reg::kGyroConfig), 0x00);
  EXPECT_EQ(f.reg(reg::kAccelConfig), 0x08);
  EXPECT_EQ(f.reg(reg::kSmplrtDiv), 9);
  EXPECT_EQ(f.reg(reg::kConfig), 0x03);
  EXPECT_EQ(f.reg(reg::kUserCtrl) & 0x30,
            0x30);  // I2C master on, I2C slave interface off (SPI only)
  EXPECT_LT(indexOf(f, reg::kPwrMgmt1, 0x01), indexOf(f, reg::kGyroConfig, 0x00));
  // AK8963: reset, power-down, fuse ROM, power-down, 16-bit continuous 100 Hz.
  const std::vector<std::pair<std::uint8_t, std::uint8_t>> ak = {{reg::kAkCntl2, 0x01},
                                                                 {reg::kAkCntl1, 0x00},
                                                                 {reg::kAkCntl1, 0x0F},
                                                                 {reg::kAkCntl1, 0x00},
                                                                 {reg::kAkCntl1, 0x16}};
  EXPECT_EQ(f.ak_writes, ak);
  // Slave 0 left reading ST1..ST2 (8 bytes) continuously.
  EXPECT_EQ(f.reg(reg::kI2cSlv0Addr), 0x8C);
  EXPECT_EQ(f.reg(reg::kI2cSlv0Reg), reg::kAkSt1);
  EXPECT_EQ(f.reg(reg::kI2cSlv0Ctrl), 0x88);
}

TEST(Mpu9250, ReadingIsInTheProtocolsLsbsAndConvertsToSi) {
  FakeMpu9250 f;
  f.fuse_asa = {192, 128, 64};  // +25 %, 0 %, -25 % sensitivity adjustment
  Mpu9250 imu(f, 100);
  ASSERT_EQ(imu.init(), ImuStatus::kOk);
  EXPECT_EQ(imu.magAdjustment()[0], 192);
  // At rest, level: +1 g on z (8192 LSB at +-4 g); turning at +10 deg/s about z (1310 LSB).
  f.setAccelGyro({0, 0, 8192}, {-131, 0, 1310});
  // AK8963 axes: x = MPU y, y = MPU x, z = -MPU z. 100 LSB = 15 uT.
  f.setMag({100, 200, 400});
  ImuRaw r;
  ASSERT_TRUE(imu.read(r));
  EXPECT_EQ(r.accel, (std::array<std::int16_t, 3>{0, 0, 8192}));
  EXPECT_EQ(r.gyro, (std::array<std::int16_t, 3>{-131, 0, 1310}));
  ASSERT_TRUE(r.mag_new);
  // hx 100 * (192 + 128) / 256 = 125 -> body y; hy 200 * 256/256 = 200 -> body x; hz 400 * 192/256
  // = 300 -> -z.
  EXPECT_EQ(r.mag, (std::array<std::int16_t, 3>{200, 125, -300}));
  const auto si = omni_fw::drivers::toSi(r);
  EXPECT_NEAR(si.accel_ms2[2], 9.80665, 1e-5);
  EXPECT_NEAR(si.gyro_rad_s[2], omni::degToRad(10.0), 1e-6);
  EXPECT_NEAR(si.gyro_rad_s[0], omni::degToRad(-1.0), 1e-6);
  EXPECT_NEAR(si.mag_t[0], 30e-6, 1e-10);
}

TEST(Mpu9250, MagnetometerOverflowOrNoNewDataIsNotANewReading) {
  FakeMpu9250 f;
  Mpu9250 imu(f, 100);
  ASSERT_EQ(imu.init(), ImuStatus::kOk);
  ImuRaw r;
  r.mag = {1, 2, 3};
  f.setMag({500, 500, 500}, /*drdy=*/true, /*overflow=*/true);
  ASSERT_TRUE(imu.read(r));
  EXPECT_FALSE(r.mag_new);
  EXPECT_EQ(r.mag, (std::array<std::int16_t, 3>{1, 2, 3}));  // last value repeated
  f.setMag({500, 500, 500}, /*drdy=*/false);
  ASSERT_TRUE(imu.read(r));
  EXPECT_FALSE(r.mag_new);
}

TEST(Mpu9250, ASensorThatDoesNotAnswerIsAClearFaultNotZeros) {
  for (auto mode : {FakeMpu9250::Mode::kMisoHigh, FakeMpu9250::Mode::kMisoLow}) {
    FakeMpu9250 f;
    f.mode = mode;
    Mpu9250 imu(f, 100);
    EXPECT_EQ(imu.init(), ImuStatus::kNoAnswer);
    EXPECT_TRUE(imu.fault());
    ImuRaw r;
    EXPECT_FALSE(imu.read(r));
    EXPECT_FALSE(imu.poll(0, r));
    EXPECT_FALSE(imu.poll(20000, r));
  }
}

TEST(Mpu9250, ABusThatTimesOutIsABusError) {
  FakeMpu9250 f;
  f.mode = FakeMpu9250::Mode::kBusTimeout;
  Mpu9250 imu(f, 100);
  EXPECT_EQ(imu.init(), ImuStatus::kBusError);
  EXPECT_TRUE(imu.fault());
}

TEST(Mpu9250, AnotherChipIsRefused) {
  FakeMpu9250 f;
  f.who_am_i = 0x68;  // an MPU-6050/6500 has no magnetometer and other scales
  Mpu9250 imu(f, 100);
  EXPECT_EQ(imu.init(), ImuStatus::kWrongDevice);
  EXPECT_TRUE(imu.fault());
}

TEST(Mpu9250, WithoutTheMagnetometerAccelAndGyroStillWork) {
  FakeMpu9250 f;
  f.ak_present = false;
  Mpu9250 imu(f, 100);
  EXPECT_EQ(imu.init(), ImuStatus::kMagNoAnswer);
  EXPECT_FALSE(imu.fault());
  f.setAccelGyro({10, 20, 30}, {1, 2, 3});
  ImuRaw r;
  ASSERT_TRUE(imu.read(r));
  EXPECT_EQ(r.accel[2], 30);
  EXPECT_FALSE(r.mag_new);
}

TEST(Mpu9250, ASensorLostAfterInitIsDetectedWithinOneSecondOfSamples) {
  FakeMpu9250 f;
  Mpu9250 imu(f, 100);
  ASSERT_EQ(imu.init(), ImuStatus::kOk);
  f.mode = FakeMpu9250::Mode::kMisoHigh;  // cable off: MISO pulled high
  ImuRaw r;
  int good = 0;
  for (int i = 0; i < 100 && imu.read(r); ++i) ++good;
  EXPECT_TRUE(imu.fault());
  EXPECT_EQ(imu.status(), ImuStatus::kNoAnswer);
  EXPECT_LT(good, 100);
}

TEST(Mpu9250, PollReadsAtTheImuRateFromA1kHzTick) {
  FakeMpu9250 f;
  Mpu9250 imu(f, 100);
  ASSERT_EQ(imu.init(), ImuStatus::kOk);
  ImuRaw r;
  int fresh = 0;
  const int reads_before = f.burst_reads;
  for (std::uint32_t t_us = 0; t_us < 1000000; t_us += 1000) fresh += imu.poll(t_us, r) ? 1 : 0;
  EXPECT_EQ(fresh, 100);
  EXPECT_EQ(f.burst_reads - reads_before, 100);
  // A tick 3 ms late does not shift the later samples off the 10 ms grid.
  int late_fresh = 0;
  for (std::uint32_t t_us = 1000000; t_us < 2000000; t_us += 1000) {
    const std::uint32_t stamp = t_us == 1000000 ? t_us + 3000 : t_us;
    if (t_us > 1000000 && t_us <= 1003000) continue;
    late_fresh += imu.poll(stamp, r) ? 1 : 0;
  }
  EXPECT_EQ(late_fresh, 100);
}

TEST(Mpu9250, OutOfRangeRatesAreClampedToWhatTheChipCanDo) {
  FakeMpu9250 f;
  EXPECT_EQ(Mpu9250(f, 0).sampleRateHz(), 4);
  EXPECT_EQ(Mpu9250(f, 5000).sampleRateHz(), 1000);
  EXPECT_EQ(Mpu9250(f, 200).samplePeriodUs(), 5000u);
}
