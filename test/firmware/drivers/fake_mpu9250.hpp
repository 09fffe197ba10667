/// @file fake_mpu9250.hpp
/// @brief Test double: an MPU-9250 register file with an AK8963 behind its
///        I2C master (slave 0), as seen through the RegisterBus interface.
///        Models what the driver relies on: reset defaults, WHO_AM_I,
///        slave-0 single reads/writes and the continuous copy into
///        EXT_SENS_DATA, the AK8963 fuse ROM readable only in fuse mode.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "omni_fw/drivers/mpu9250.hpp"

namespace omni_fw_test {

namespace reg = omni_fw::drivers::mpu9250_reg;

class FakeMpu9250 : public omni_fw::drivers::RegisterBus {
 public:
  enum class Mode { kPresent, kMisoHigh, kMisoLow, kBusTimeout };
  Mode mode = Mode::kPresent;
  bool ak_present = true;
  std::uint8_t who_am_i = reg::kWhoAmIMpu9250;
  std::array<std::uint8_t, 3> fuse_asa{{128, 128, 128}};
  std::vector<std::pair<std::uint8_t, std::uint8_t>> writes;  ///< every register write, in order
  std::vector<std::pair<std::uint8_t, std::uint8_t>> ak_writes;
  std::uint32_t delayed_ms = 0;
  int burst_reads = 0;

  FakeMpu9250() { reset(); }

  /// Sets the 14 data bytes (big-endian) of accel, temperature 0, gyro.
  void setAccelGyro(std::array<std::int16_t, 3> a, std::array<std::int16_t, 3> g) {
    for (int i = 0; i < 3; ++i) {
      put16be(reg::kAccelXoutH + 2 * i, a[i]);
      put16be(0x43 + 2 * i, g[i]);
    }
  }
  /// Sets the AK8963 output registers (little-endian) and its ST1/ST2.
  void setMag(std::array<std::int16_t, 3> h, bool drdy = true, bool overflow = false) {
    for (int i = 0; i < 3; ++i) {
      ak_[0x03 + 2 * i] = static_cast<std::uint8_t>(h[i] & 0xFF);
      ak_[0x04 + 2 * i] = static_cast<std::uint8_t>((h[i] >> 8) & 0xFF);
    }
    ak_[0x02] = drdy ? 0x01 : 0x00;
    ak_[0x09] = static_cast<std::uint8_t>(0x10 | (overflow ? 0x08 : 0x00));  // BITM 16-bit, HOFL
  }
  std::uint8_t reg(std::uint8_t r) const { return regs_[r]; }
  std::uint8_t akReg(std::uint8_t r) const { return ak_[r]; }

  bool writeRegister(std::uint8_t r, std::uint8_t v) override {
    if (mode == Mode::kBusTimeout) return false;
    if (mode != Mode::kPresent) return true;  // the bus works, nobody listens
    writes.emplace_back(r, v);
    if (r == reg::kPwrMgmt1 && (v & 0x80) != 0) {
      reset();
      return true;
    }
    if (r == reg::kWhoAmI) return true;  // read-only
    regs_[r] = v;
    if (r == reg::kI2cSlv0Ctrl && (v & 0x80) != 0) slaveTransaction();
    return true;
  }

  bool readRegisters(std::uint8_t first, std::uint8_t* out, std::size_t n) override {
    if (mode == Mode::kBusTimeout) return false;
    if (first == reg::kAccelXoutH) ++burst_reads;
    // The I2C master copies slave 0's block at every sample; model it at read time.
    if (continuous_ && first <= reg::kExtSensData00 && first + n > reg::kExtSensData00)
      copySlaveBlock();
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = mode == Mode::kMisoHigh
                   ? 0xFF
                   : (mode == Mode::kMisoLow ? 0x00 : regs_[(first + i) & 0x7F]);
    }
    return true;
  }

  void delayMs(std::uint32_t ms) override { delayed_ms += ms; }

 private:
  void reset() {
    regs_.fill(0);
    regs_[reg::kPwrMgmt1] = 0x01;  // reset value (register map 4.28)
    regs_[reg::kWhoAmI] = who_am_i;
    continuous_ = false;
  }
  void put16be(int r, std::int16_t v) {
    regs_[r] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
    regs_[r + 1] = static_cast<std::uint8_t>(v & 0xFF);
  }
  void slaveTransaction() {
    const std::uint8_t addr = regs_[reg::kI2cSlv0Addr];
    const std::uint8_t r = regs_[reg::kI2cSlv0Reg];
    const std::uint8_t len = regs_[reg::kI2cSlv0Ctrl] & 0x0F;
    if ((addr & 0x7F) != reg::kAkAddress || !ak_present) {
      for (int i = 0; i < len; ++i) regs_[reg::kExtSensData00 + i] = 0;  // NACK: nothing copied in
      continuous_ = false;
      return;
    }
    if ((addr & 0x80) == 0) {
      ak_writes.emplace_back(r, regs_[reg::kI2cSlv0Do]);
      if (r == reg::kAkCntl2 && (regs_[reg::kI2cSlv0Do] & 1) != 0)
        ak_[reg::kAkCntl1] = 0;
      else
        ak_[r] = regs_[reg::kI2cSlv0Do];
      continuous_ = false;
      return;
    }
    continuous_ = true;  // a read stays enabled: repeated at every sample
    copySlaveBlock();
  }
  void copySlaveBlock() {
    const std::uint8_t r = regs_[reg::kI2cSlv0Reg];
    const std::uint8_t len = regs_[reg::kI2cSlv0Ctrl] & 0x0F;
    for (int i = 0; i < len; ++i) {
      const int a = r + i;
      const bool fuse = a >= reg::kAkAsax && a < reg::kAkAsax + 3;
      std::uint8_t v = ak_[a & 0x1F];
      if (a == reg::kAkWia) v = reg::kAkWiaValue;
      if (fuse) v = ak_[reg::kAkCntl1] == reg::kAkCntl1FuseRom ? fuse_asa[a - reg::kAkAsax] : 0;
      regs_[reg::kExtSensData00 + i] = v;
    }
  }

  std::array<std::uint8_t, 128> regs_{};
  std::array<std::uint8_t, 32> ak_{};
  bool continuous_ = false;
};

}  // namespace omni_fw_test
