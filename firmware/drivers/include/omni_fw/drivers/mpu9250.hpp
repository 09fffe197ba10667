/// @file mpu9250.hpp
/// @brief InvenSense MPU-9250 (accelerometer + gyroscope) with its AK8963
///        magnetometer, over SPI (a RegisterBus).
///
/// Register addresses and bits: InvenSense "MPU-9250 Register Map and
/// Descriptions" RM-MPU-9250A-00 rev 1.6, and the AK8963 datasheet (AKM,
/// MS1356-E-02). The AK8963 sits on the MPU's auxiliary I2C bus; the MPU's
/// I2C master (slave 0) copies its 8 output registers into EXT_SENS_DATA at
/// every sample, so one 22-byte SPI burst from ACCEL_XOUT_H reads all nine
/// axes.
///
/// Scaling is the protocol's (docs/serial_protocol.md, TELEMETRY): gyro
/// FS_SEL 0 (131 LSB per deg/s, +-250 deg/s), accel AFS_SEL 1 (8192 LSB/g,
/// +-4 g), AK8963 16-bit (0.15 uT/LSB) after the fuse-ROM sensitivity
/// adjustment. Axes: the MPU's accel/gyro axes are taken as body axes
/// (board mounted x forward, y left, z up: REP-103); the AK8963's axes are
/// rotated into that frame (its x is the MPU's y, its z points down).
///
/// Faults: init() checks WHO_AM_I and the AK8963's WIA; poll() re-checks
/// WHO_AM_I once per second, so a sensor that stops answering (MISO reads
/// 0x00 or 0xFF) raises fault() within a second instead of streaming zeros
/// as data.
#pragma once

#include <array>
#include <cstdint>

#include "omni_fw/drivers/register_bus.hpp"

namespace omni_fw {
namespace drivers {

namespace mpu9250_reg {
constexpr std::uint8_t kSmplrtDiv = 0x19, kConfig = 0x1A, kGyroConfig = 0x1B, kAccelConfig = 0x1C,
                       kAccelConfig2 = 0x1D, kI2cMstCtrl = 0x24, kI2cSlv0Addr = 0x25,
                       kI2cSlv0Reg = 0x26, kI2cSlv0Ctrl = 0x27, kAccelXoutH = 0x3B,
                       kExtSensData00 = 0x49, kI2cSlv0Do = 0x63, kUserCtrl = 0x6A, kPwrMgmt1 = 0x6B,
                       kPwrMgmt2 = 0x6C, kWhoAmI = 0x75;
constexpr std::uint8_t kWhoAmIMpu9250 = 0x71, kWhoAmIMpu9255 = 0x73;
constexpr std::uint8_t kReadFlag = 0x80;  ///< SPI: MSB of the address byte set = read
// AK8963 (I2C address 0x0C)
constexpr std::uint8_t kAkAddress = 0x0C, kAkWia = 0x00, kAkSt1 = 0x02, kAkCntl1 = 0x0A,
                       kAkCntl2 = 0x0B, kAkAsax = 0x10;
constexpr std::uint8_t kAkWiaValue = 0x48;
constexpr std::uint8_t kAkCntl1PowerDown = 0x00, kAkCntl1FuseRom = 0x0F,
                       kAkCntl1Continuous100Hz16Bit = 0x16;
}  // namespace mpu9250_reg

enum class ImuStatus : std::uint8_t {
  kOk = 0,
  kNotInitialized,
  kBusError,          ///< an SPI transfer timed out
  kNoAnswer,          ///< WHO_AM_I read 0x00 or 0xFF: nothing drives MISO
  kWrongDevice,       ///< WHO_AM_I is another chip's
  kConfigNotApplied,  ///< a configuration register did not read back as written
  kMagNoAnswer,       ///< accel/gyro fine, the AK8963 did not answer (mag reads 0)
};

/// One reading in the protocol's LSBs, body axes.
struct ImuRaw {
  std::array<std::int16_t, 3> accel{};  ///< LSB 9.80665/8192 m/s^2
  std::array<std::int16_t, 3> gyro{};   ///< LSB 1/131 deg/s
  std::array<std::int16_t, 3> mag{};    ///< LSB 0.15 uT (sensitivity-adjusted)
  bool mag_new = false;                 ///< the AK8963 had a new, non-overflowed sample
};

/// The same reading in SI units.
struct ImuSi {
  std::array<float, 3> accel_ms2{};
  std::array<float, 3> gyro_rad_s{};
  std::array<float, 3> mag_t{};
};
ImuSi toSi(const ImuRaw& raw);

class Mpu9250 {
 public:
  /// `sample_rate_hz`: output rate (1 kHz / (1 + SMPLRT_DIV)), 4..1000;
  /// out-of-range values are clamped to it (valid() says whether it was).
  Mpu9250(RegisterBus& bus, std::uint16_t sample_rate_hz);

  /// Resets and configures the chip and the AK8963 (~150 ms of delays).
  /// Returns the status; anything but kOk and kMagNoAnswer is a fault.
  ImuStatus init();
  /// Call often (every 1 kHz tick); reads the sensor when a sample period
  /// has passed since the last read. Returns true with a new reading in
  /// `out` (the protocol's IMU_NEW); false when not due or faulted.
  bool poll(std::uint32_t now_us, ImuRaw& out);
  /// Reads one sample now. False on a fault (bus error or lost WHO_AM_I).
  bool read(ImuRaw& out);

  ImuStatus status() const { return status_; }
  /// The clear fault flag: true unless the accel/gyro are configured and answering.
  bool fault() const { return status_ != ImuStatus::kOk && status_ != ImuStatus::kMagNoAnswer; }
  std::uint16_t sampleRateHz() const { return rate_hz_; }
  std::uint32_t samplePeriodUs() const { return period_us_; }
  const std::array<std::uint8_t, 3>& magAdjustment() const { return asa_; }

 private:
  bool write(std::uint8_t reg, std::uint8_t value);
  bool akWrite(std::uint8_t reg, std::uint8_t value);
  bool akRead(std::uint8_t reg, std::uint8_t* out, std::uint8_t count);
  ImuStatus checkWhoAmI();
  ImuStatus fail(ImuStatus s) { return status_ = s; }

  RegisterBus& bus_;
  std::uint16_t rate_hz_;
  std::uint32_t period_us_;
  ImuStatus status_ = ImuStatus::kNotInitialized;
  bool mag_ok_ = false;
  std::array<std::uint8_t, 3> asa_{{128, 128, 128}};  ///< 128 = no adjustment
  std::uint32_t last_read_us_ = 0;
  bool have_read_ = false;
  std::uint32_t reads_since_check_ = 0;
};

}  // namespace drivers
}  // namespace omni_fw
