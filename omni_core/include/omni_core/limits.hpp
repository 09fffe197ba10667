/// @file limits.hpp
/// @brief Wheel-speed saturation that keeps the direction of motion, and
///        per-axis velocity and acceleration limits on twists.
#pragma once

#include <algorithm>
#include <cmath>

#include "omni_core/kinematics.hpp"
#include "omni_core/se2.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Scales all wheel speeds by one common factor so that none exceeds
/// max_wheel_speed_rad_s. Because IK is linear, the scaled speeds produce the
/// same twist direction (vx : vy : wz kept), only slower. Returns the factor
/// applied, in (0, 1]. Non-finite speeds zero the whole vector (factor 0).
template <int N>
double saturateWheelSpeeds(WheelVector<N>& wheel_speeds_rad_s, double max_wheel_speed_rad_s) {
  if (!wheel_speeds_rad_s.allFinite()) {
    wheel_speeds_rad_s.setZero();
    return 0.0;
  }
  const double peak = wheel_speeds_rad_s.cwiseAbs().maxCoeff();
  if (peak <= max_wheel_speed_rad_s) return 1.0;
  const double factor = max_wheel_speed_rad_s / peak;
  wheel_speeds_rad_s *= factor;
  return factor;
}

/// Per-axis limits, in body axes. Velocity limits are symmetric.
struct TwistLimits {
  double max_vx_m_s = 1.0;        ///< |vx| limit [m/s], > 0
  double max_vy_m_s = 1.0;        ///< |vy| limit [m/s], > 0
  double max_wz_rad_s = 3.0;      ///< |wz| limit [rad/s], > 0
  double max_ax_m_s2 = 2.0;       ///< |dvx/dt| limit [m/s^2], > 0 (inf disables)
  double max_ay_m_s2 = 2.0;       ///< |dvy/dt| limit [m/s^2], > 0 (inf disables)
  double max_alpha_rad_s2 = 6.0;  ///< |dwz/dt| limit [rad/s^2], > 0 (inf disables)
};

inline void validateTwistLimits(const TwistLimits& l) {
  const double inf = std::numeric_limits<double>::infinity();
  requireInRange("max_vx_m_s", l.max_vx_m_s, 0.0, Bound::kOpen, inf, Bound::kClosed);
  requireInRange("max_vy_m_s", l.max_vy_m_s, 0.0, Bound::kOpen, inf, Bound::kClosed);
  requireInRange("max_wz_rad_s", l.max_wz_rad_s, 0.0, Bound::kOpen, inf, Bound::kClosed);
  requireInRange("max_ax_m_s2", l.max_ax_m_s2, 0.0, Bound::kOpen, inf, Bound::kClosed);
  requireInRange("max_ay_m_s2", l.max_ay_m_s2, 0.0, Bound::kOpen, inf, Bound::kClosed);
  requireInRange("max_alpha_rad_s2", l.max_alpha_rad_s2, 0.0, Bound::kOpen, inf, Bound::kClosed);
}

/// Stateful limiter: clamps each axis to its velocity limit, then limits the
/// change from the previous output to max_accel * dt per axis (the
/// diff_drive_controller convention). Non-finite commands are rejected: the
/// limiter then ramps towards zero and counts the rejection.
class TwistLimiter {
 public:
  explicit TwistLimiter(const TwistLimits& limits) : limits_(limits) {
    validateTwistLimits(limits_);
  }

  /// Limits `command` given the time since the previous call. dt_s <= 0 or
  /// non-finite returns the previous output unchanged.
  Twist2 limit(const Twist2& command, double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return last_;
    Twist2 target = command;
    if (!std::isfinite(command.vx_m_s) || !std::isfinite(command.vy_m_s) ||
        !std::isfinite(command.wz_rad_s)) {
      ++rejected_commands_;
      target = Twist2{};
    }
    last_.vx_m_s = step(last_.vx_m_s, target.vx_m_s, limits_.max_vx_m_s, limits_.max_ax_m_s2, dt_s);
    last_.vy_m_s = step(last_.vy_m_s, target.vy_m_s, limits_.max_vy_m_s, limits_.max_ay_m_s2, dt_s);
    last_.wz_rad_s =
        step(last_.wz_rad_s, target.wz_rad_s, limits_.max_wz_rad_s, limits_.max_alpha_rad_s2, dt_s);
    return last_;
  }

  /// Sets the limiter's memory (e.g. to the measured twist, or zero on e-stop).
  void reset(const Twist2& current = Twist2{}) { last_ = current; }
  const Twist2& last() const { return last_; }
  long rejectedCommands() const { return rejected_commands_; }
  const TwistLimits& limits() const { return limits_; }

 private:
  static double step(double previous, double target, double max_abs, double max_rate, double dt_s) {
    const double clamped = std::clamp(target, -max_abs, max_abs);
    const double max_change = max_rate * dt_s;  // inf * dt = inf: no accel limit
    return previous + std::clamp(clamped - previous, -max_change, max_change);
  }

  TwistLimits limits_;
  Twist2 last_{};
  long rejected_commands_ = 0;
};

}  // namespace omni
