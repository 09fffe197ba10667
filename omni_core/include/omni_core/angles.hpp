/// @file angles.hpp
/// @brief Angle wrapping and conversions. All angles in radians unless the
///        name says `_deg`. Counter-clockwise is positive (REP-103).
#pragma once

#include <cmath>

namespace omni {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Degrees to radians.
constexpr double degToRad(double angle_deg) { return angle_deg * (kPi / 180.0); }
/// Radians to degrees.
constexpr double radToDeg(double angle_rad) { return angle_rad * (180.0 / kPi); }

/// Wraps an angle to [-pi, pi). Non-finite input is returned unchanged (NaN stays NaN).
inline double wrapToPi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  if (angle_rad >= -kPi && angle_rad < kPi) return angle_rad;  // fast path, exact
  double wrapped = std::fmod(angle_rad + kPi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  wrapped -= kPi;
  // fmod of values just below a multiple of 2*pi can round up to exactly pi.
  return wrapped >= kPi ? wrapped - kTwoPi : wrapped;
}

/// Wraps an angle to [0, 2*pi).
inline double wrapToTwoPi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::fmod(angle_rad, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped >= kTwoPi ? 0.0 : wrapped;
}

/// Shortest signed rotation from `from_rad` to `to_rad`, in [-pi, pi).
inline double angleDifference(double to_rad, double from_rad) {
  return wrapToPi(to_rad - from_rad);
}

/// Weighted blend of two angles on the circle: returns a + weight_b * (b - a)
/// along the shortest arc, wrapped to [-pi, pi). weight_b = 0.5 is the
/// wrap-safe form of the paper's eq. (17).
inline double blendAngles(double a_rad, double b_rad, double weight_b) {
  return wrapToPi(a_rad + weight_b * angleDifference(b_rad, a_rad));
}

}  // namespace omni
