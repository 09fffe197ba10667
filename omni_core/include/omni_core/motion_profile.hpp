/// @file motion_profile.hpp
/// @brief Trapezoidal (accelerate, cruise, decelerate) profile along a
///        distance, from rest to rest. Used to move the position controller's
///        reference smoothly along each straight segment or turn, so the
///        controller tracks a moving point with feed-forward instead of
///        chasing a far target (which is what bends the paper's paths).
#pragma once

#include <algorithm>
#include <cmath>

#include "omni_core/validation.hpp"

namespace omni {

/// Sampled state of a profile.
struct ProfileState {
  double position = 0.0;  ///< travelled along the profile [m or rad]
  double velocity = 0.0;  ///< [m/s or rad/s], >= 0
};

class TrapezoidalProfile {
 public:
  TrapezoidalProfile() = default;

  /// distance >= 0, max_velocity > 0, max_acceleration > 0 (same unit family).
  TrapezoidalProfile(double distance, double max_velocity, double max_acceleration)
      : distance_(distance), v_max_(max_velocity), a_max_(max_acceleration) {
    requireNonNegative("profile.distance", distance);
    requireFinite("profile.distance", distance);
    requirePositive("profile.max_velocity", max_velocity);
    requirePositive("profile.max_acceleration", max_acceleration);
    const double accel_distance = v_max_ * v_max_ / a_max_;  // accelerate + decelerate
    if (distance_ < accel_distance) {
      // Triangular: never reaches v_max.
      t_accel_ = std::sqrt(distance_ / a_max_);
      v_peak_ = a_max_ * t_accel_;
      t_cruise_ = 0.0;
    } else {
      t_accel_ = v_max_ / a_max_;
      v_peak_ = v_max_;
      t_cruise_ = (distance_ - accel_distance) / v_max_;
    }
    duration_ = 2.0 * t_accel_ + t_cruise_;
  }

  /// State at time t_s since the start (clamped to [0, duration]).
  ProfileState sample(double t_s) const {
    const double t = std::clamp(t_s, 0.0, duration_);
    if (t < t_accel_) return {0.5 * a_max_ * t * t, a_max_ * t};
    const double s_accel = 0.5 * a_max_ * t_accel_ * t_accel_;
    if (t < t_accel_ + t_cruise_) return {s_accel + v_peak_ * (t - t_accel_), v_peak_};
    const double td = duration_ - t;  // time left
    if (t >= duration_) return {distance_, 0.0};
    return {distance_ - 0.5 * a_max_ * td * td, a_max_ * td};
  }

  double duration() const { return duration_; }  ///< [s]
  double distance() const { return distance_; }
  double peakVelocity() const { return v_peak_; }

 private:
  double distance_ = 0.0;
  double v_max_ = 1.0;
  double a_max_ = 1.0;
  double t_accel_ = 0.0;
  double t_cruise_ = 0.0;
  double v_peak_ = 0.0;
  double duration_ = 0.0;
};

}  // namespace omni
