/// @file odometry.hpp
/// @brief The paper's literal odometry and fusion, eq. (12)-(19), kept as a
///        named alternative so its errors can be shown on the same data.
///
/// Literally (Sec. II.C):
///   K_enc      = pi * D_enc                           (12, with D for R)
///   X_distance = pulses_1 / resolution_1 * K_enc1      (13)  total, encoder 1 only
///   Y_distance = pulses_2 / resolution_2 * K_enc2      (14)  total, encoder 2 only
///   theta      = (Enc2 + Enc3) / (2 d_enc)             (15)  [rad]
///   psi        = 0.5 theta + 0.5 yaw_IMU               (17)  arithmetic blend
///   X_actual   = X_distance cos(psi) + Y_distance sin(psi)      (18)
///   Y_actual   = Y_distance cos(psi) - X_distance sin(psi)      (19)
///
/// Eq. (18)-(19) rotate by -psi, i.e. they take psi clockwise-positive. Our
/// yaw is counter-clockwise positive (REP-103), so psi_paper = -yaw and the
/// rotation becomes the usual body-to-world one. What stays literal, and is
/// wrong (docs/departures.md, eq. (13)-(19)): totals are rotated by the current
/// heading instead of integrating each increment at its own heading; x and y
/// ignore the rotation an off-centre encoder sees; the blend is arithmetic.
/// The encoder roles follow presets::paperFollowerLayout (1 along +x, 2 along
/// +y at the front, 3 along -y at the rear, so Enc2 + Enc3 = 2 d_enc theta).
#pragma once

#include <array>
#include <cstdint>

#include "omni_core/angles.hpp"
#include "omni_core/paper/heading_blend.hpp"
#include "omni_core/se2.hpp"
#include "omni_core/validation.hpp"

namespace omni {
namespace paper {

struct PaperOdometryConfig {
  std::array<double, 3> wheel_diameter_m{0.058, 0.058, 0.058};   ///< D_enc per encoder [m]
  std::array<double, 3> counts_per_rev{2000.0, 2000.0, 2000.0};  ///< resolution_enc
  double encoder_distance_m = 0.2;                               ///< d_enc of eq. (15) [m]
  /// false: eq. (17) exactly as printed (0.5 a + 0.5 b, wrong across +-180 deg);
  /// true: the same 0.5/0.5 blend taken on the circle.
  bool wrap_safe_blend = false;
};

class PaperOdometry {
 public:
  explicit PaperOdometry(const PaperOdometryConfig& config) : cfg_(config) {
    for (int k = 0; k < 3; ++k) {
      requirePositive("paper.wheel_diameter_m[" + std::to_string(k) + "]",
                      cfg_.wheel_diameter_m[k]);
      requirePositive("paper.counts_per_rev[" + std::to_string(k) + "]", cfg_.counts_per_rev[k]);
      circumference_per_count_[k] = kPi * cfg_.wheel_diameter_m[k] / cfg_.counts_per_rev[k];
    }
    requirePositive("paper.encoder_distance_m", cfg_.encoder_distance_m);
  }

  /// Accumulates follower count increments and returns the pose of eq. (18)-(19).
  /// imu_yaw_rad: the IMU's yaw relative to the start heading, CCW positive.
  Pose2 update(const std::array<std::int64_t, 3>& count_deltas, double imu_yaw_rad) {
    for (int k = 0; k < 3; ++k) total_counts_[k] += count_deltas[k];
    const double x_distance = total_counts_[0] * circumference_per_count_[0];  // (13)
    const double y_distance = total_counts_[1] * circumference_per_count_[1];  // (14)
    const double enc2 = total_counts_[1] * circumference_per_count_[1];
    const double enc3 = total_counts_[2] * circumference_per_count_[2];
    const double theta = (enc2 + enc3) / (2.0 * cfg_.encoder_distance_m);  // (15)
    const double psi = cfg_.wrap_safe_blend ? blendWrapSafe(theta, imu_yaw_rad)
                                            : blendLiteral(theta, imu_yaw_rad);  // (17)
    const double c = std::cos(start_.yaw_rad + psi);
    const double s = std::sin(start_.yaw_rad + psi);
    // (18)-(19) with psi_paper = -psi (clockwise-positive in the paper).
    pose_.x_m = start_.x_m + x_distance * c - y_distance * s;
    pose_.y_m = start_.y_m + y_distance * c + x_distance * s;
    pose_.yaw_rad = wrapToPi(start_.yaw_rad + psi);
    encoder_heading_rad_ = theta;
    return pose_;
  }

  /// Restarts the totals at `start` (the route's origin).
  void reset(const Pose2& start = Pose2{}) {
    total_counts_ = {0, 0, 0};
    start_ = start;
    pose_ = start;
  }

  const Pose2& pose() const { return pose_; }
  double encoderHeadingRad() const { return encoder_heading_rad_; }

 private:
  PaperOdometryConfig cfg_;
  std::array<double, 3> circumference_per_count_{};
  std::array<std::int64_t, 3> total_counts_{0, 0, 0};
  Pose2 start_{};
  Pose2 pose_{};
  double encoder_heading_rad_ = 0.0;
};

}  // namespace paper
}  // namespace omni
