/// @file limits.hpp
/// @brief Wheel-speed saturation that keeps the direction of motion, and
///        body-axis velocity and acceleration limits on twists that keep it
///        too (one common factor for vx, vy and wz).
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

/// Scales `twist` by the largest common factor k in [0, 1] for which
/// |k vx| <= max_x, |k vy| <= max_y and |k wz| <= max_wz (bounds > 0; an
/// infinite bound never binds). All three components get the same factor, so
/// the result is parallel to `twist`: (vx : vy : wz) is kept.
///
/// Why one factor: clipping each axis on its own changes the ratios. A
/// command (2.0, 1.0, 0) clipped to 0.5 per axis becomes (0.5, 0.5, 0), a
/// 45 deg path instead of the 26.6 deg one asked for, and a ramp from rest
/// under per-axis rate limits starts at 45 deg whatever was asked; clipping
/// wz apart from (vx, vy) changes the curvature of the path. The common
/// factor gives (0.5, 0.25, 0): slower, on the same line. The same function
/// limits the change per step (the bounds are max_accel * dt), so a velocity
/// ramp moves along the straight line from the old twist to the new one.
/// `twist` must be finite (callers check); the result is then finite.
inline Twist2 scaleIntoBox(const Twist2& twist, double max_x, double max_y, double max_wz) {
  double k = 1.0;
  // Written as comparisons so that an infinite bound or a zero component
  // never forms inf / inf or 0 / 0.
  auto bind = [&k](double v, double max_abs) {
    const double a = std::abs(v);
    if (a > max_abs) k = std::min(k, max_abs / a);
  };
  bind(twist.vx_m_s, max_x);
  bind(twist.vy_m_s, max_y);
  bind(twist.wz_rad_s, max_wz);
  if (k == 1.0) return twist;  // within the box: untouched, bit for bit
  return Twist2{k * twist.vx_m_s, k * twist.vy_m_s, k * twist.wz_rad_s};
}

/// One step from `from` towards `to`, the change scaled by one common
/// factor so that no axis changes by more than its bound (max_accel * dt;
/// inf * dt = inf: that axis has no rate limit). When the whole change fits
/// the result is from + (to - from), i.e. `to` up to rounding, and exactly
/// zero when `to` is zero. Used by TwistLimiter and by controlled stops.
inline Twist2 stepTowards(const Twist2& from, const Twist2& to, double max_dvx, double max_dvy,
                          double max_dwz) {
  const Twist2 change = scaleIntoBox(
      Twist2{to.vx_m_s - from.vx_m_s, to.vy_m_s - from.vy_m_s, to.wz_rad_s - from.wz_rad_s},
      max_dvx, max_dvy, max_dwz);
  return Twist2{from.vx_m_s + change.vx_m_s, from.vy_m_s + change.vy_m_s,
                from.wz_rad_s + change.wz_rad_s};
}

/// Stateful limiter: scales the command into the velocity limits, then
/// limits the change from the previous output to max_accel * dt per axis,
/// both by one common factor for (vx, vy, wz) (scaleIntoBox: per-axis
/// clipping bends the path). Non-finite commands are rejected: the limiter
/// then ramps towards zero and counts the rejection.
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
    target = scaleIntoBox(target, limits_.max_vx_m_s, limits_.max_vy_m_s, limits_.max_wz_rad_s);
    last_ = stepTowards(last_, target, limits_.max_ax_m_s2 * dt_s, limits_.max_ay_m_s2 * dt_s,
                        limits_.max_alpha_rad_s2 * dt_s);
    return last_;
  }

  /// Sets the limiter's memory (e.g. to the measured twist, or zero on e-stop).
  void reset(const Twist2& current = Twist2{}) { last_ = current; }
  const Twist2& last() const { return last_; }
  long rejectedCommands() const { return rejected_commands_; }
  const TwistLimits& limits() const { return limits_; }

 private:
  TwistLimits limits_;
  Twist2 last_{};
  long rejected_commands_ = 0;
};

}  // namespace omni
