/// @file heading_blend.hpp
/// @brief The paper's fixed 0.5/0.5 heading blend of eq. (17), literal and
///        wrap-safe. The project fuses headings with
///        omni::ComplementaryHeadingFilter (heading_fusion.hpp) instead.
///
/// Headings are ENU yaw in radians, CCW positive (REP-103).
#pragma once

#include "omni_core/angles.hpp"

namespace omni {
namespace paper {

/// Weight of each source in the paper's eq. (17): psi = 0.5 a + 0.5 b.
inline constexpr double kBlendWeight = 0.5;

/// Eq. (17) exactly as printed: 0.5 * rotary + 0.5 * imu, arithmetic.
///
/// Kept only so the paper's estimator can be reproduced. It is wrong near
/// +-180 deg (docs/departures.md, eq. (17)): 179 deg and -179 deg give 0 deg instead
/// of 180 deg, because the arithmetic mean of two angles is not their mean on
/// the circle. Use blendWrapSafe or omni::ComplementaryHeadingFilter instead.
inline double blendLiteral(double rotary_yaw_rad, double imu_yaw_rad) {
  return kBlendWeight * rotary_yaw_rad + kBlendWeight * imu_yaw_rad;
}

/// Eq. (17) on the circle: the point halfway along the shortest arc between
/// the two headings (blendAngles with weight 0.5), wrapped to [-pi, pi).
/// 179 deg and -179 deg give -180 deg (== 180 deg). Still a fixed 50/50 split,
/// not a frequency-weighted complementary filter.
inline double blendWrapSafe(double rotary_yaw_rad, double imu_yaw_rad) {
  return blendAngles(rotary_yaw_rad, imu_yaw_rad, kBlendWeight);
}

}  // namespace paper
}  // namespace omni
