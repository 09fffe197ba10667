/// @file presets.hpp
/// @brief Wheel layouts: the paper's 4-wheel X base, a 3-wheel kiwi base and a
///        4-wheel mecanum base (the last two prove the model is general).
#pragma once

#include <array>
#include <cmath>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"
#include "omni_core/wheel_geometry.hpp"

namespace omni {
namespace presets {

/// Paper's wheel angles alpha_i (Sec. II.A, Fig. 1) [deg].
inline constexpr std::array<double, 4> kPaperAlphaDeg{45.0, 135.0, 225.0, 315.0};

/// A wheel at distance d and position angle beta (CCW from +x), rolling along
/// the counter-clockwise tangent: then w*R = -sin(beta) vx + cos(beta) vy + d wz.
inline WheelGeometry tangentialWheel(double beta_rad, double distance_m, double radius_m) {
  WheelGeometry w;
  w.position_m = Eigen::Vector2d(distance_m * std::cos(beta_rad), distance_m * std::sin(beta_rad));
  w.rolling_direction = Eigen::Vector2d(-std::sin(beta_rad), std::cos(beta_rad));
  w.radius_m = radius_m;
  w.roller_angle_rad = 0.0;
  return w;
}

/// The paper's X base, eq. (5) with the lever corrected from R to d:
///   w_i = (sin(a_i) vx + cos(a_i) vy + d wz) / R,  a = 45, 135, 225, 315 deg.
/// With vx, vy in REP-103 axes this is reproduced by wheel i at position angle
/// beta_i = -a_i (docs/conventions.md, wheel order; docs/departures.md, eq. (5)): wheel 1
/// front-right, 2 rear-right, 3 rear-left, 4 front-left, each rolling along the CCW tangent.
inline std::array<WheelGeometry, 4> paperXBase(double wheel_radius_m, double wheel_distance_m) {
  requirePositive("wheel_radius_m", wheel_radius_m);
  requirePositive("wheel_distance_m", wheel_distance_m);
  std::array<WheelGeometry, 4> wheels{};
  for (int i = 0; i < 4; ++i) {
    wheels[i] = tangentialWheel(-degToRad(kPaperAlphaDeg[i]), wheel_distance_m, wheel_radius_m);
  }
  return wheels;
}

/// Three omni wheels 120 deg apart (kiwi drive), wheel 1 at the front
/// (beta = 0, 120, 240 deg), each rolling along the CCW tangent.
inline std::array<WheelGeometry, 3> kiwiBase(double wheel_radius_m, double wheel_distance_m) {
  requirePositive("wheel_radius_m", wheel_radius_m);
  requirePositive("wheel_distance_m", wheel_distance_m);
  std::array<WheelGeometry, 3> wheels{};
  for (int i = 0; i < 3; ++i) {
    wheels[i] = tangentialWheel(degToRad(120.0 * i), wheel_distance_m, wheel_radius_m);
  }
  return wheels;
}

/// Four mecanum wheels, rolling forward (+x), order front-left, front-right,
/// rear-left, rear-right (as in wpimath), 45 deg rollers in the usual "X"
/// roller pattern seen from above. Gives the textbook
///   w = (vx -+ vy -+ (lx + ly) wz) / R
/// with signs FL (-, -), FR (+, +), RL (+, -), RR (-, +).
inline std::array<WheelGeometry, 4> mecanumBase(double wheel_radius_m, double half_length_m,
                                                double half_width_m) {
  requirePositive("wheel_radius_m", wheel_radius_m);
  requirePositive("half_length_m", half_length_m);
  requirePositive("half_width_m", half_width_m);
  const double q = degToRad(45.0);
  const std::array<Eigen::Vector2d, 4> pos{Eigen::Vector2d(half_length_m, half_width_m),
                                           Eigen::Vector2d(half_length_m, -half_width_m),
                                           Eigen::Vector2d(-half_length_m, half_width_m),
                                           Eigen::Vector2d(-half_length_m, -half_width_m)};
  const std::array<double, 4> roller{-q, q, q, -q};
  std::array<WheelGeometry, 4> wheels{};
  for (int i = 0; i < 4; ++i) {
    wheels[i].position_m = pos[i];
    wheels[i].rolling_direction = Eigen::Vector2d(1.0, 0.0);
    wheels[i].radius_m = wheel_radius_m;
    wheels[i].roller_angle_rad = roller[i];
  }
  return wheels;
}

}  // namespace presets
}  // namespace omni
