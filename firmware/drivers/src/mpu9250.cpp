#include "omni_fw/drivers/mpu9250.hpp"

#include "omni_protocol/protocol.hpp"

namespace omni_fw {
namespace drivers {

using namespace mpu9250_reg;

namespace {
constexpr std::uint16_t kMinRateHz = 4,
                        kMaxRateHz = 1000;  // SMPLRT_DIV is 8 bits: 1 kHz / 256 = 3.9 Hz
constexpr std::uint8_t kPwrMgmt1Reset = 0x80, kPwrMgmt1ClockPll = 0x01;
constexpr std::uint8_t kUserCtrlI2cMstEn = 0x20, kUserCtrlI2cIfDis = 0x10;
constexpr std::uint8_t kConfigDlpf41Hz = 0x03, kAccelConfig2Dlpf41Hz = 0x03;
constexpr std::uint8_t kGyroFs250 = 0x00, kAccelFs4g = 0x08;
constexpr std::uint8_t kI2cMst400kHz = 0x0D;
constexpr std::uint8_t kSlvEnable = 0x80;
constexpr std::uint8_t kAkSt1Drdy = 0x01, kAkSt2Hofl = 0x08;
constexpr std::uint8_t kAkBlock = 8;          // ST1, HXL..HZH, ST2
constexpr std::uint32_t kResetDelayMs = 100;  // register map 4.28: wait after H_RESET
constexpr std::uint32_t kI2cDelayMs = 10;  // one auxiliary-bus transaction at 400 kHz, with margin

std::uint16_t clampRate(std::uint16_t hz) {
  return hz < kMinRateHz ? kMinRateHz : (hz > kMaxRateHz ? kMaxRateHz : hz);
}

std::int16_t be16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[0] << 8) | p[1]));
}
std::int16_t le16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((p[1] << 8) | p[0]));
}
// AK8963 datasheet 8.3.11: Hadj = H * ((ASA - 128) * 0.5 / 128 + 1) = H * (ASA + 128) / 256.
std::int16_t adjust(std::int16_t h, std::uint8_t asa) {
  const std::int32_t v =
      (static_cast<std::int32_t>(h) * (static_cast<std::int32_t>(asa) + 128)) / 256;
  return static_cast<std::int16_t>(v > 32767 ? 32767 : (v < -32768 ? -32768 : v));
}
std::int16_t negate(std::int16_t v) { return static_cast<std::int16_t>(v == -32768 ? 32767 : -v); }
}  // namespace

ImuSi toSi(const ImuRaw& raw) {
  // The protocol's LSBs: TELEMETRY carries these raw values, so the host and
  // the MCU scale them alike.
  constexpr auto kAccel = static_cast<float>(omni::protocol::kAccelLsbMs2);
  constexpr auto kGyro = static_cast<float>(omni::protocol::kGyroLsbRadS);
  constexpr auto kMag = static_cast<float>(omni::protocol::kMagLsbTesla);
  ImuSi si;
  for (int i = 0; i < 3; ++i) {
    si.accel_ms2[i] = static_cast<float>(raw.accel[i]) * kAccel;
    si.gyro_rad_s[i] = static_cast<float>(raw.gyro[i]) * kGyro;
    si.mag_t[i] = static_cast<float>(raw.mag[i]) * kMag;
  }
  return si;
}

Mpu9250::Mpu9250(RegisterBus& bus, std::uint16_t sample_rate_hz)
    : bus_(bus), rate_hz_(clampRate(sample_rate_hz)), period_us_(1000000u / rate_hz_) {}

bool Mpu9250::write(std::uint8_t reg, std::uint8_t value) { return bus_.writeRegister(reg, value); }

bool Mpu9250::akWrite(std::uint8_t reg, std::uint8_t value) {
  const bool ok = write(kI2cSlv0Addr, kAkAddress) && write(kI2cSlv0Reg, reg) &&
                  write(kI2cSlv0Do, value) && write(kI2cSlv0Ctrl, kSlvEnable | 1);
  bus_.delayMs(kI2cDelayMs);
  return ok;
}

bool Mpu9250::akRead(std::uint8_t reg, std::uint8_t* out, std::uint8_t count) {
  if (!(write(kI2cSlv0Addr, kAkAddress | kReadFlag) && write(kI2cSlv0Reg, reg) &&
        write(kI2cSlv0Ctrl, static_cast<std::uint8_t>(kSlvEnable | count)))) {
    return false;
  }
  bus_.delayMs(kI2cDelayMs);
  return bus_.readRegisters(kExtSensData00, out, count);
}

ImuStatus Mpu9250::checkWhoAmI() {
  std::uint8_t who = 0;
  if (!bus_.readRegisters(kWhoAmI, &who, 1)) return ImuStatus::kBusError;
  if (who == 0x00 || who == 0xFF) return ImuStatus::kNoAnswer;
  if (who != kWhoAmIMpu9250 && who != kWhoAmIMpu9255) return ImuStatus::kWrongDevice;
  return ImuStatus::kOk;
}

ImuStatus Mpu9250::init() {
  have_read_ = false;
  mag_ok_ = false;
  if (!write(kPwrMgmt1, kPwrMgmt1Reset)) return fail(ImuStatus::kBusError);
  bus_.delayMs(kResetDelayMs);
  if (!write(kPwrMgmt1, kPwrMgmt1ClockPll)) return fail(ImuStatus::kBusError);
  if (const ImuStatus who = checkWhoAmI(); who != ImuStatus::kOk) return fail(who);

  const auto div = static_cast<std::uint8_t>(1000u / rate_hz_ - 1u);
  const bool configured =
      write(kUserCtrl, kUserCtrlI2cMstEn | kUserCtrlI2cIfDis) && write(kPwrMgmt2, 0x00) &&
      write(kConfig, kConfigDlpf41Hz) && write(kSmplrtDiv, div) && write(kGyroConfig, kGyroFs250) &&
      write(kAccelConfig, kAccelFs4g) && write(kAccelConfig2, kAccelConfig2Dlpf41Hz) &&
      write(kI2cMstCtrl, kI2cMst400kHz);
  if (!configured) return fail(ImuStatus::kBusError);
  // Read back the full-scale settings: the scale of every value depends on them.
  std::uint8_t fs[2] = {0xFF, 0xFF};
  if (!bus_.readRegisters(kGyroConfig, fs, 2)) return fail(ImuStatus::kBusError);
  if ((fs[0] & 0x18) != kGyroFs250 || (fs[1] & 0x18) != kAccelFs4g)
    return fail(ImuStatus::kConfigNotApplied);

  // AK8963: soft reset, identity, fuse-ROM sensitivity, then 16-bit continuous 100 Hz.
  std::uint8_t wia = 0;
  if (!akWrite(kAkCntl2, 0x01) || !akRead(kAkWia, &wia, 1)) return fail(ImuStatus::kBusError);
  if (wia == kAkWiaValue) {
    std::uint8_t asa[3] = {128, 128, 128};
    mag_ok_ = akWrite(kAkCntl1, kAkCntl1PowerDown) && akWrite(kAkCntl1, kAkCntl1FuseRom) &&
              akRead(kAkAsax, asa, 3) && akWrite(kAkCntl1, kAkCntl1PowerDown) &&
              akWrite(kAkCntl1, kAkCntl1Continuous100Hz16Bit);
    asa_ = {asa[0], asa[1], asa[2]};
    // Slave 0 now reads ST1..ST2 into EXT_SENS_DATA at every sample.
    mag_ok_ = mag_ok_ && write(kI2cSlv0Addr, kAkAddress | kReadFlag) &&
              write(kI2cSlv0Reg, kAkSt1) && write(kI2cSlv0Ctrl, kSlvEnable | kAkBlock);
  }
  return fail(mag_ok_ ? ImuStatus::kOk : ImuStatus::kMagNoAnswer);
}

bool Mpu9250::read(ImuRaw& out) {
  if (fault()) return false;
  // Once per second of samples, make sure the chip is still there.
  if (++reads_since_check_ >= rate_hz_) {
    reads_since_check_ = 0;
    if (const ImuStatus who = checkWhoAmI(); who != ImuStatus::kOk) {
      fail(who);
      return false;
    }
  }
  // ACCEL_XOUT_H .. GYRO_ZOUT_L (14 bytes, temperature in the middle), then
  // EXT_SENS_DATA_00..07 = AK8963 ST1, HXL..HZH, ST2.
  std::uint8_t b[14 + kAkBlock];
  if (!bus_.readRegisters(kAccelXoutH, b, sizeof b)) {
    fail(ImuStatus::kBusError);
    return false;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    out.accel[i] = be16(b + 2 * i);
    out.gyro[i] = be16(b + 8 + 2 * i);
  }
  const std::uint8_t* ak = b + 14;
  out.mag_new = mag_ok_ && (ak[0] & kAkSt1Drdy) != 0 && (ak[7] & kAkSt2Hofl) == 0;
  if (out.mag_new) {
    const std::int16_t hx = adjust(le16(ak + 1), asa_[0]);
    const std::int16_t hy = adjust(le16(ak + 3), asa_[1]);
    const std::int16_t hz = adjust(le16(ak + 5), asa_[2]);
    out.mag = {hy, hx, negate(hz)};  // AK8963 axes -> MPU accel/gyro axes
  }
  return true;
}

bool Mpu9250::poll(std::uint32_t now_us, ImuRaw& out) {
  if (fault()) return false;
  if (have_read_ && now_us - last_read_us_ < period_us_) return false;
  // Keep the schedule on the sample grid (no drift from a late tick).
  last_read_us_ = have_read_ ? last_read_us_ + period_us_ : now_us;
  if (now_us - last_read_us_ >= period_us_)
    last_read_us_ = now_us;  // more than a period late: resync
  have_read_ = true;
  return read(out);
}

}  // namespace drivers
}  // namespace omni_fw
