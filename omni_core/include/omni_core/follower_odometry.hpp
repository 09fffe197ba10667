/// @file follower_odometry.hpp
/// @brief Odometry from three passive follower (tracking) encoder wheels at
///        arbitrary, configured mount poses, integrated exactly on SE(2).
///
/// Follower k at body position p_k rolling along unit u_k measures the
/// displacement of its contact point along u_k:
///
///   s_k = u_k . (d + dyaw * z x p_k) = u_kx dx + u_ky dy + (p_k x u_k)_z dyaw
///
/// Three followers give A * (dx, dy, dyaw) = s with A's rows
/// [u_kx, u_ky, p_kx u_ky - p_ky u_kx]; A^-1 is computed once. This replaces
/// the paper's eq. (13)-(15), which take x from encoder 1 alone and y from
/// encoder 2 alone and so count the rotation seen by an off-centre encoder as
/// translation (docs/departures.md, eq. (13)-(15)). s_k uses the wheel circumference
/// pi * D (eq. (12) corrected: the paper prints R_enc * pi).
///
/// Strictly, s_k integrates u_k . v(t) over the step in the body frame; for a
/// twist constant over the step that is exactly (twist * dt) . row, so the
/// solve yields the se(2) increment and expBodyDelta() its exact arc.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cstdint>
#include <sstream>

#include "omni_core/angles.hpp"
#include "omni_core/encoder.hpp"
#include "omni_core/se2.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// One follower encoder wheel, in base_link (REP-103).
struct FollowerEncoderGeometry {
  Eigen::Vector2d position_m{0.0, 0.0};         ///< contact point [m]
  Eigen::Vector2d rolling_direction{1.0, 0.0};  ///< unit; + counts move the contact this way
  double wheel_diameter_m = 0.058;              ///< follower wheel diameter [m], > 0
  double counts_per_rev = 2000.0;               ///< counts per follower revolution, > 0
};

using FollowerLayout = std::array<FollowerEncoderGeometry, 3>;

namespace presets {
/// The paper's layout (Fig. 1, as far as the text describes it): encoder 1
/// measures x, encoders 2 and 3 are parallel on opposite sides and measure y;
/// eq. (15) takes the heading from (enc2 + enc3) / (2 d_enc). Mount positions
/// (the figure gives no numbers): 1 at (0, -d_enc) rolling +x, 2 at (d_enc, 0)
/// rolling +y, 3 at (-d_enc, 0) rolling -y. Then s2 + s3 = 2 d_enc dyaw.
inline FollowerLayout paperFollowerLayout(double encoder_distance_m, double wheel_diameter_m,
                                          double counts_per_rev) {
  requirePositive("encoder_distance_m", encoder_distance_m);
  const double d = encoder_distance_m;
  FollowerLayout l{};
  l[0].position_m = {0.0, -d};
  l[0].rolling_direction = {1.0, 0.0};
  l[1].position_m = {d, 0.0};
  l[1].rolling_direction = {0.0, 1.0};
  l[2].position_m = {-d, 0.0};
  l[2].rolling_direction = {0.0, -1.0};
  for (auto& f : l) {
    f.wheel_diameter_m = wheel_diameter_m;
    f.counts_per_rev = counts_per_rev;
  }
  return l;
}
}  // namespace presets

/// Exact 3x3 follower-encoder odometry.
class FollowerOdometry {
 public:
  /// Validates the layout (unit directions, positive sizes, A invertible).
  explicit FollowerOdometry(const FollowerLayout& layout) : layout_(layout) {
    Eigen::Matrix3d a;
    for (int k = 0; k < 3; ++k) {
      const std::string p = "followers[" + std::to_string(k) + "].";
      const FollowerEncoderGeometry& f = layout_[k];
      requireFinite(p + "position_m.x", f.position_m.x());
      requireFinite(p + "position_m.y", f.position_m.y());
      requireInRange(p + "rolling_direction.norm", f.rolling_direction.norm(),
                     1.0 - kUnitNormTolerance, Bound::kClosed, 1.0 + kUnitNormTolerance,
                     Bound::kClosed);
      requirePositive(p + "wheel_diameter_m", f.wheel_diameter_m);
      requirePositive(p + "counts_per_rev", f.counts_per_rev);
      const Eigen::Vector2d& u = f.rolling_direction;
      a.row(k) << u.x(), u.y(), f.position_m.x() * u.y() - f.position_m.y() * u.x();
      metres_per_count_[k] = kPi * f.wheel_diameter_m / f.counts_per_rev;
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
    if (lu.rank() < 3 || lu.rcond() < 1e-6) {
      std::ostringstream s;
      s << "layout is singular (rank " << lu.rank() << ", rcond " << lu.rcond()
        << "): the three followers cannot resolve dx, dy and dyaw";
      failParameter("followers", s.str());
    }
    a_ = a;
    a_inv_ = a.inverse();
  }

  /// Body increment from the three encoders' count increments.
  BodyDelta deltaFromCounts(const std::array<std::int64_t, 3>& count_deltas) const {
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) s[k] = static_cast<double>(count_deltas[k]) * metres_per_count_[k];
    return deltaFromDistances(s);
  }

  /// Body increment from the three contact-point displacements [m].
  BodyDelta deltaFromDistances(const Eigen::Vector3d& distances_m) const {
    const Eigen::Vector3d xi = a_inv_ * distances_m;
    return BodyDelta{xi.x(), xi.y(), xi.z()};
  }

  /// Distances each follower would measure for a body increment (the model;
  /// used by tests and the simulator's sanity checks).
  Eigen::Vector3d distancesFromDelta(const BodyDelta& d) const {
    return a_ * Eigen::Vector3d(d.dx_m, d.dy_m, d.dyaw_rad);
  }

  double metresPerCount(int k) const { return metres_per_count_[k]; }
  const Eigen::Matrix3d& measurementMatrix() const { return a_; }
  const FollowerLayout& layout() const { return layout_; }

 private:
  FollowerLayout layout_;
  Eigen::Matrix3d a_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d a_inv_ = Eigen::Matrix3d::Identity();
  std::array<double, 3> metres_per_count_{};
};

}  // namespace omni
