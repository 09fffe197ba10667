/// @file position_controller.hpp
/// @brief Pose error -> body twist: one PID per world axis (x, y, yaw) plus
///        the reference's own velocity as feed-forward, then the body-axis
///        velocity and acceleration limits (TwistLimiter: one common factor
///        for vx, vy, wz, so the limited twist keeps its direction).
///
/// The paper (Sec. III.C, Fig. 4) closes the position loop on the external
/// encoders and the IMU with hand-tuned PIDs but gives no structure. Here the
/// errors are taken in the world (odom) frame, where a straight reference
/// segment is straight, and rotated into the body frame by the estimated
/// heading only at the output, so a heading error cannot bend the path.
#pragma once

#include <cmath>

#include "omni_core/angles.hpp"
#include "omni_core/limits.hpp"
#include "omni_core/pid.hpp"
#include "omni_core/se2.hpp"

namespace omni {

/// Velocity of the reference in the world frame.
struct WorldVelocity {
  double vx_m_s = 0.0;    ///< along world x [m/s]
  double vy_m_s = 0.0;    ///< along world y [m/s]
  double wz_rad_s = 0.0;  ///< yaw rate, CCW + [rad/s]
};

struct PositionControllerConfig {
  PidConfig x{{2.5, 4.0, 0.0},       0.0, -1.0, 1.0,
              AntiWindup::kClamping, 0.0};  ///< world x, output m/s
  PidConfig y{{2.5, 4.0, 0.0},       0.0, -1.0, 1.0,
              AntiWindup::kClamping, 0.0};  ///< world y, output m/s
  PidConfig yaw{{3.0, 4.0, 0.0},       0.0, -2.0, 2.0,
                AntiWindup::kClamping, 0.0};  ///< yaw, output rad/s
  TwistLimits limits{};                       ///< body-axis limits applied to the sum
};

class PositionController {
 public:
  explicit PositionController(const PositionControllerConfig& config)
      : x_(config.x), y_(config.y), yaw_(config.yaw), limiter_(config.limits) {}

  /// One step. `reference` and `feed_forward` describe where the robot should
  /// be and how fast that point moves; `estimate` is the odometry pose.
  Twist2 update(const Pose2& reference, const WorldVelocity& feed_forward, const Pose2& estimate,
                double dt_s) {
    return update(reference, feed_forward, estimate, std::cos(estimate.yaw_rad),
                  std::sin(estimate.yaw_rad), dt_s);
  }

  /// The same, with cos/sin of estimate.yaw_rad supplied by the caller (the
  /// PoseEstimator computes them anyway; saves a sin/cos per step).
  Twist2 update(const Pose2& reference, const WorldVelocity& feed_forward, const Pose2& estimate,
                double cos_yaw, double sin_yaw, double dt_s) {
    if (!initialized_) {
      unwrapped_yaw_ = estimate.yaw_rad;
      last_yaw_ = estimate.yaw_rad;
      initialized_ = true;
    }
    unwrapped_yaw_ += angleDifference(estimate.yaw_rad, last_yaw_);
    last_yaw_ = estimate.yaw_rad;

    const double ux = feed_forward.vx_m_s + x_.update(reference.x_m, estimate.x_m, dt_s);
    const double uy = feed_forward.vy_m_s + y_.update(reference.y_m, estimate.y_m, dt_s);
    // Yaw PID on an unwrapped heading so the derivative never sees a 2 pi jump.
    const double yaw_setpoint =
        unwrapped_yaw_ + angleDifference(reference.yaw_rad, estimate.yaw_rad);
    const double uw = feed_forward.wz_rad_s + yaw_.update(yaw_setpoint, unwrapped_yaw_, dt_s);

    const Twist2 body{cos_yaw * ux + sin_yaw * uy, -sin_yaw * ux + cos_yaw * uy, uw};
    return limiter_.limit(body, dt_s);
  }

  /// Clears integrators and the limiter (e.g. before a new route or after an e-stop).
  void reset() {
    x_.reset();
    y_.reset();
    yaw_.reset();
    limiter_.reset();
    initialized_ = false;
  }

  const TwistLimiter& limiter() const { return limiter_; }

 private:
  Pid x_;
  Pid y_;
  Pid yaw_;
  TwistLimiter limiter_;
  bool initialized_ = false;
  double unwrapped_yaw_ = 0.0;
  double last_yaw_ = 0.0;
};

}  // namespace omni
