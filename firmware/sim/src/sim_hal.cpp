#include "omni_fw_sim/sim_hal.hpp"

#include <algorithm>

#include "omni_protocol/protocol.hpp"

namespace omni_fw {

namespace proto = omni::protocol;

ImuRaw imuToRegisters(const omni::ImuReading& r) {
  ImuRaw raw;
  for (std::size_t a = 0; a < 3; ++a) {
    raw.accel[a] = proto::toRaw16(r.accel_m_s2[a], proto::kAccelLsbMs2);
    raw.gyro[a] = proto::toRaw16(r.gyro_rad_s[a], proto::kGyroLsbRadS);
    raw.mag[a] = proto::toRaw16(r.mag_tesla[a], proto::kMagLsbTesla);
  }
  return raw;
}

double SimHal::motorVoltage(int wheel, double supply_v) const {
  const MotorCommand& c = cmd_[static_cast<std::size_t>(wheel)];
  const double v = static_cast<double>(c.duty) * supply_v;
  return c.reverse ? -v : v;
}

ImuStatus SimHal::readImu(ImuRaw& out) {
  if (imu_fault_) return ImuStatus::kFault;
  if (!imu_new_) return ImuStatus::kNoNewSample;
  out = imu_;
  imu_new_ = false;
  return ImuStatus::kNewSample;
}

std::size_t SimHal::uartRead(std::uint8_t* out, std::size_t capacity) {
  const std::size_t n = std::min(capacity, rx_.size());
  std::copy_n(rx_.begin(), n, out);
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

}  // namespace omni_fw
