/// @file attitude_ned.hpp
/// @brief The paper's literal attitude forms, eq. (6)-(11), in its own
///        north-east-down world and forward-right-down body axes. The project
///        uses the FLU/ENU re-derivation in imu_attitude.hpp; these stay to
///        check that mapping (v_frd = (x, -y, -z) of v_flu, yaw_enu = pi/2 - yaw_ned).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "omni_core/angles.hpp"

namespace omni {
/// The paper's own NED/FRD forms, kept for comparison with the FLU/ENU
/// functions of imu_attitude.hpp. Inputs are FRD body vectors: v_frd = (x, -y, -z) of the
/// FLU reading. Angles are NED ZYX Euler angles (pitch positive nose up,
/// yaw clockwise from north).
namespace paper {

/// Eq. (7), roll = arctan(fy / fz), with the specific force of eq. (6)
/// (at rest f_frd = (0, 0, -g)). Since fy = -g cos(pitch) sin(roll) and
/// fz = -g cos(pitch) cos(roll), the quadrant-correct two-argument form is
/// atan2(-fy, -fz): the same ratio as printed, never a division by zero, and
/// right also beyond +-90 deg of roll.
inline double rollNed(const Eigen::Vector3d& accel_frd) {
  return wrapToPi(std::atan2(-accel_frd.y(), -accel_frd.z()));
}

/// Eq. (7) exactly as printed: arctan(fy / fz). Equals rollNed only for
/// |roll| < 90 deg (beyond that it is off by pi), and divides by fz.
inline double rollNedAsPrinted(const Eigen::Vector3d& accel_frd) {
  return std::atan(accel_frd.y() / accel_frd.z());
}

/// Pitch consistent with eq. (6): fx = g sin(pitch), so
/// pitch = atan2(fx, sqrt(fy^2 + fz^2)).
///
/// Correction: eq. (8) prints arctan(-fx / sqrt(fy^2 + fz^2)), which with
/// the paper's own eq. (6) returns *minus* the pitch. The printed sign is
/// right for a sensor that reports the gravity vector (+g on the down axis
/// at rest), not the specific force of eq. (6). See pitchNedAsPrinted.
inline double pitchNed(const Eigen::Vector3d& accel_frd) {
  return std::atan2(accel_frd.x(), std::hypot(accel_frd.y(), accel_frd.z()));
}

/// Eq. (8) exactly as printed (with atan2 for robustness):
/// atan2(-fx, sqrt(fy^2 + fz^2)). Fed eq. (6) specific force in FRD this is
/// -pitch_ned (which numerically equals the FLU pitch).
inline double pitchNedAsPrinted(const Eigen::Vector3d& accel_frd) {
  return std::atan2(-accel_frd.x(), std::hypot(accel_frd.y(), accel_frd.z()));
}

/// Eq. (11) as corrected in docs/departures.md (the printed left-hand side
/// reuses phi; it is the yaw psi):
///   psi = atan2(-my cos(roll) + mz sin(roll),
///               mx cos(pitch) + my sin(pitch) sin(roll) + mz sin(pitch) cos(roll)).
/// FRD body reading, NED roll and pitch (pitch positive nose up, e.g. from
/// pitchNed). Returns the magnetic heading, clockwise from magnetic north,
/// in [-pi, pi); the paper applies no declination.
/// (Eq. (10), the body-from-NED rotation it inverts, is misprinted, e.g. a
/// cos(theta)cos(theta) entry; it is not implemented.)
inline double yawNed(const Eigen::Vector3d& mag_frd, double roll_rad, double pitch_rad) {
  const double sr = std::sin(roll_rad);
  const double cr = std::cos(roll_rad);
  const double sp = std::sin(pitch_rad);
  const double cp = std::cos(pitch_rad);
  return wrapToPi(std::atan2(-mag_frd.y() * cr + mag_frd.z() * sr,
                             mag_frd.x() * cp + mag_frd.y() * sp * sr + mag_frd.z() * sp * cr));
}

/// Paper NED yaw (clockwise from north) to project ENU yaw (CCW from east).
inline double nedYawToEnu(double yaw_ned_rad) { return wrapToPi(kPi / 2.0 - yaw_ned_rad); }

}  // namespace paper
}  // namespace omni
