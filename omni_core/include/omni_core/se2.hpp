/// @file se2.hpp
/// @brief Planar pose, twist and exact SE(2) integration.
///
/// Frames follow REP-103/REP-105: the pose is base_link in odom (x forward,
/// y left, yaw counter-clockwise positive from odom +x). A twist is expressed
/// in base_link (body) axes.
#pragma once

#include <cmath>

#include "omni_core/angles.hpp"

namespace omni {

/// Pose of the body in the world (odom) frame.
struct Pose2 {
  double x_m = 0.0;      ///< position along world x [m]
  double y_m = 0.0;      ///< position along world y [m]
  double yaw_rad = 0.0;  ///< heading, CCW positive from world +x [rad], in [-pi, pi)
};

/// Velocity of the body, in body axes (REP-103: x forward, y left, CCW +).
struct Twist2 {
  double vx_m_s = 0.0;    ///< forward velocity [m/s]
  double vy_m_s = 0.0;    ///< leftward velocity [m/s]
  double wz_rad_s = 0.0;  ///< yaw rate, CCW positive [rad/s]
};

/// A body-frame motion increment over one step: the twist times dt, i.e. the
/// se(2) element whose exponential is the pose change (exact when the twist
/// was constant over the step).
struct BodyDelta {
  double dx_m = 0.0;      ///< forward displacement [m]
  double dy_m = 0.0;      ///< leftward displacement [m]
  double dyaw_rad = 0.0;  ///< heading change, CCW positive [rad]
};

/// Below this |dyaw| the exact-arc coefficients are evaluated from their
/// Taylor series. A 10 ms control step turns far less than this, so the
/// common case costs no sin/cos; the truncation error there is below
/// t^10/39916800 (2.5e-18 at t = 0.1), i.e. within 1 ulp.
inline constexpr double kSmallAngleRad = 0.1;

/// Coefficients of the SE(2) left Jacobian V(t) = [[a, -b], [b, a]] with
/// a = sin(t)/t, b = (1 - cos t)/t, with an explicit small-angle branch.
inline void arcCoefficients(double dyaw_rad, double& a, double& b) {
  const double t = dyaw_rad;
  if (std::abs(t) < kSmallAngleRad) {
    const double t2 = t * t;
    // Horner form of 1 - t^2/3! + t^4/5! - t^6/7! + t^8/9! and
    // t (1/2! - t^2/4! + t^4/6! - t^6/8! + t^8/10!).
    a = 1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362880.0))));
    b = t * (0.5 + t2 * (-1.0 / 24.0 +
                         t2 * (1.0 / 720.0 + t2 * (-1.0 / 40320.0 + t2 * (1.0 / 3628800.0)))));
  } else {
    a = std::sin(t) / t;
    // 1 - cos t = 2 sin^2(t/2): no cancellation for small t.
    const double h = std::sin(0.5 * t);
    b = 2.0 * h * h / t;
  }
}

/// sin and cos of t; for |t| < kSmallAngleRad from their Taylor series (no
/// libm call; truncation below t^10/10! = 2.8e-17 at t = 0.1).
inline void sinCos(double t, double& sin_t, double& cos_t) {
  if (std::abs(t) < kSmallAngleRad) {
    const double t2 = t * t;
    sin_t = t * (1.0 + t2 * (-1.0 / 6.0 +
                             t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362880.0)))));
    cos_t = 1.0 +
            t2 * (-0.5 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0 +
                                                  t2 * (1.0 / 40320.0 + t2 * (-1.0 / 3628800.0)))));
  } else {
    sin_t = std::sin(t);
    cos_t = std::cos(t);
  }
}

/// Exponential map: the pose change, in the frame of the starting pose, of a
/// body moving with constant twist for one step (an exact circular arc).
inline Pose2 expBodyDelta(const BodyDelta& d) {
  double a = 0.0;
  double b = 0.0;
  arcCoefficients(d.dyaw_rad, a, b);
  return Pose2{a * d.dx_m - b * d.dy_m, b * d.dx_m + a * d.dy_m, d.dyaw_rad};
}

/// Composes world pose `p` with a pose change `d` expressed in p's body frame.
inline Pose2 compose(const Pose2& p, const Pose2& d) {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  return Pose2{p.x_m + c * d.x_m - s * d.y_m, p.y_m + s * d.x_m + c * d.y_m,
               wrapToPi(p.yaw_rad + d.yaw_rad)};
}

/// Integrates one body increment exactly on SE(2) (exact arc).
inline Pose2 integrateExact(const Pose2& p, const BodyDelta& d) {
  return compose(p, expBodyDelta(d));
}

/// Expresses world pose `b` in the body frame of world pose `a` (a^-1 * b).
inline Pose2 relativePose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  return Pose2{c * dx + s * dy, -s * dx + c * dy, angleDifference(b.yaw_rad, a.yaw_rad)};
}

/// Rotates a world-frame vector into the body frame of heading yaw_rad.
inline void worldToBody(double yaw_rad, double wx, double wy, double& bx, double& by) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  bx = c * wx + s * wy;
  by = -s * wx + c * wy;
}

/// Rotates a body-frame vector into the world frame.
inline void bodyToWorld(double yaw_rad, double bx, double by, double& wx, double& wy) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  wx = c * bx - s * by;
  wy = s * bx + c * by;
}

}  // namespace omni
