/// @file wheel_geometry.hpp
/// @brief Geometry of one driven wheel (omni or mecanum) on a planar base.
///
/// Model (derived in docs/kinematics.md): the hub of wheel i sits at body
/// position p_i and, spinning at w_i, drives its contact point along the
/// rolling direction r_i at R_i * w_i. The passive rollers let the contact
/// slide freely along f_i, the axle direction turned by the roller angle
/// gamma_i (gamma = 0 for an omni wheel, +-45 deg for mecanum). Only the
/// velocity component along n_i = rot(gamma_i) * r_i (perpendicular to f_i)
/// is constrained:
///
///   R_i * w_i * (r_i . n_i) = n_i . (v + wz * z x p_i)
///   =>  w_i = [ n_x, n_y, p_x n_y - p_y n_x ] . (vx, vy, wz) / (R_i cos(gamma_i))
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// One driven wheel. Body frame REP-103 (x forward, y left).
struct WheelGeometry {
  Eigen::Vector2d position_m{0.0, 0.0};         ///< hub contact point in base_link [m]
  Eigen::Vector2d rolling_direction{1.0, 0.0};  ///< unit: contact motion per +w
  double radius_m = 0.05;                       ///< wheel radius [m], > 0
  double roller_angle_rad = 0.0;                ///< 0 omni, +-pi/4 mecanum; |.| < 80 deg
};

/// Largest accepted |roller_angle_rad|: at 90 deg the wheel cannot drive.
inline constexpr double kMaxRollerAngleRad = degToRad(80.0);

/// Validates one wheel; `index` is used in the parameter name ("wheels[2].radius_m").
inline void validateWheel(const WheelGeometry& w, int index) {
  const std::string prefix = "wheels[" + std::to_string(index) + "].";
  requireFinite(prefix + "position_m.x", w.position_m.x());
  requireFinite(prefix + "position_m.y", w.position_m.y());
  requireInRange(prefix + "rolling_direction.norm", w.rolling_direction.norm(),
                 1.0 - kUnitNormTolerance, Bound::kClosed, 1.0 + kUnitNormTolerance,
                 Bound::kClosed);
  requirePositive(prefix + "radius_m", w.radius_m);
  requireFinite(prefix + "radius_m", w.radius_m);
  requireInRange(prefix + "roller_angle_rad", w.roller_angle_rad, -kMaxRollerAngleRad,
                 Bound::kClosed, kMaxRollerAngleRad, Bound::kClosed);
}

/// Row of the inverse-kinematics matrix of one wheel: w_i = row . (vx, vy, wz).
inline Eigen::RowVector3d inverseKinematicsRow(const WheelGeometry& w) {
  const double c = std::cos(w.roller_angle_rad);
  const double s = std::sin(w.roller_angle_rad);
  const Eigen::Vector2d& r = w.rolling_direction;
  const Eigen::Vector2d n(c * r.x() - s * r.y(), s * r.x() + c * r.y());
  const Eigen::Vector2d& p = w.position_m;
  const double lever = p.x() * n.y() - p.y() * n.x();  // (p x n)_z
  return Eigen::RowVector3d(n.x(), n.y(), lever) / (w.radius_m * c);
}

}  // namespace omni
