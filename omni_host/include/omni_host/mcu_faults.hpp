/// @file mcu_faults.hpp
/// @brief What the host does about the microcontroller's fault word
///        (LinkStatus::mcu_faults; bits and sentences in
///        omni_protocol/faults.hpp): the one decision "may this robot
///        drive?", used by the drive loop (DriveSupervisor) and so by
///        `omni run`, `omni calibrate` and the ROS driver alike.
///
/// Rule: every blocking fault refuses to drive, with a message naming it.
/// The one exception the user can ask for: a missing IMU with
/// allow_no_imu (`omni run --allow-no-imu`, the driver's ~allow_no_imu):
/// the robot then drives on the follower odometry alone (no gyro, no
/// compass), and the calibration does not wait for a gyro bias.
#pragma once

#include <cstdint>
#include <string>

namespace omni {
namespace host {

struct McuFaultVerdict {
  bool refuse = false;       ///< do not drive: set points held at zero, commands refused
  bool imu_missing = false;  ///< the IMU bit is set (allowed or not)
  bool without_imu = false;  ///< allowed: drive on the followers, no gyro bias to wait for
  std::string message;       ///< why it refuses (empty when it does not)
};

/// The names of the set bits, ", "-separated ("imu_missing, tick_overrun");
/// a bit the table does not know is "fault_bit_N". "" for 0.
std::string mcuFaultNames(std::uint32_t faults);

/// One sentence per set bit, "; "-separated, each followed by its name in
/// brackets: "the microcontroller reports no IMU (MPU-9250 did not answer)
/// [imu_missing]".
std::string mcuFaultSentences(std::uint32_t faults);

/// The decision for `faults` (see the file comment).
McuFaultVerdict assessMcuFaults(std::uint32_t faults, bool allow_no_imu);

}  // namespace host
}  // namespace omni
