#include "omni_host/mcu_faults.hpp"

#include "omni_protocol/faults.hpp"

namespace omni {
namespace host {

namespace proto = omni::protocol;

namespace {

/// Calls f(bit, name, message) for every set bit, lowest first.
template <class F>
void forEachFault(std::uint32_t faults, F&& f) {
  for (int b = 0; b < 32; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((faults & bit) == 0) continue;
    const proto::FaultInfo* info = proto::faultInfo(bit);
    if (info != nullptr) {
      f(info->name, std::string(info->message));
    } else {
      const std::string name = "fault_bit_" + std::to_string(b);
      f(name.c_str(), "the microcontroller reports fault bit " + std::to_string(b) +
                          ", which this host does not know (a newer firmware?)");
    }
  }
}

std::string join(std::uint32_t faults, bool sentences) {
  std::string out;
  forEachFault(faults, [&](const char* name, const std::string& message) {
    if (!out.empty()) out += sentences ? "; " : ", ";
    out += sentences ? message + " [" + name + "]" : std::string(name);
  });
  return out;
}

}  // namespace

std::string mcuFaultNames(std::uint32_t faults) { return join(faults, false); }

std::string mcuFaultSentences(std::uint32_t faults) { return join(faults, true); }

McuFaultVerdict assessMcuFaults(std::uint32_t faults, bool allow_no_imu) {
  McuFaultVerdict v;
  v.imu_missing = (faults & proto::kFaultImuMissing) != 0;
  std::uint32_t blocking = proto::blockingFaults(faults);
  if (v.imu_missing && allow_no_imu) {
    blocking &= ~static_cast<std::uint32_t>(proto::kFaultImuMissing);
    v.without_imu = true;
  }
  if (blocking == 0) return v;
  v.refuse = true;
  v.message = "refusing to drive: " + mcuFaultSentences(blocking);
  if ((blocking & proto::kFaultImuMissing) != 0) {
    v.message +=
        " (to move the robot without it, on the follower odometry alone: omni run "
        "--allow-no-imu, or the driver's ~allow_no_imu)";
  }
  return v;
}

}  // namespace host
}  // namespace omni
