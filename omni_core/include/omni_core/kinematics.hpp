/// @file kinematics.hpp
/// @brief Inverse and least-squares forward kinematics of an N-wheel base.
///
/// One object owns the fixed-size N x 3 inverse-kinematics matrix J (rows from
/// wheel_geometry.hpp) and its precomputed left pseudo-inverse
/// J+ = (J^T J)^-1 J^T, so forward() is one 3 x N product. For the paper's
/// 4-wheel X base, J is the matrix of eq. (4)/(5) with the rotation lever
/// corrected from R to d (docs/departures.md, eq. (1), (3)-(5)).
///
/// Wheel speeds are in rad/s, positive in each wheel's rolling direction.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <sstream>

#include "omni_core/se2.hpp"
#include "omni_core/validation.hpp"
#include "omni_core/wheel_geometry.hpp"

namespace omni {

template <int N>
using WheelVector = Eigen::Matrix<double, N, 1>;

template <int N>
class OmniKinematics {
  static_assert(N >= 3, "a holonomic base needs at least three wheels");

 public:
  using Wheels = std::array<WheelGeometry, N>;
  using IkMatrix = Eigen::Matrix<double, N, 3>;
  using FkMatrix = Eigen::Matrix<double, 3, N>;

  /// Builds J and J+. Throws std::invalid_argument naming the bad parameter,
  /// or if the wheels cannot observe all three twist components (rank < 3).
  explicit OmniKinematics(const Wheels& wheels) : wheels_(wheels) {
    for (int i = 0; i < N; ++i) {
      validateWheel(wheels_[i], i);
      ik_.row(i) = inverseKinematicsRow(wheels_[i]);
    }
    const Eigen::Matrix3d normal = ik_.transpose() * ik_;
    // Reciprocal condition estimate of J^T J: reject layouts that cannot
    // resolve vx, vy and wz (e.g. all wheels parallel).
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(normal);
    if (lu.rank() < 3 || lu.rcond() < 1e-9) {
      std::ostringstream s;
      s << "layout has rank " << lu.rank() << " (rcond " << lu.rcond()
        << "); the wheels must span vx, vy and wz";
      failParameter("wheels", s.str());
    }
    fk_ = normal.inverse() * ik_.transpose();
  }

  /// Twist (body axes) -> wheel speeds [rad/s].
  WheelVector<N> inverse(const Twist2& twist) const {
    return ik_ * Eigen::Vector3d(twist.vx_m_s, twist.vy_m_s, twist.wz_rad_s);
  }

  /// Wheel speeds [rad/s] -> least-squares twist (exact if the wheels agree).
  Twist2 forward(const WheelVector<N>& wheel_speeds_rad_s) const {
    const Eigen::Vector3d v = fk_ * wheel_speeds_rad_s;
    return Twist2{v.x(), v.y(), v.z()};
  }

  /// Wheel angle increments [rad] -> least-squares body increment.
  BodyDelta forwardDelta(const WheelVector<N>& wheel_deltas_rad) const {
    const Eigen::Vector3d v = fk_ * wheel_deltas_rad;
    return BodyDelta{v.x(), v.y(), v.z()};
  }

  /// Residual of the least-squares fit: wheel speeds minus IK(FK(speeds)).
  /// Non-zero when wheels slip or disagree (only possible for N > 3).
  WheelVector<N> residual(const WheelVector<N>& wheel_speeds_rad_s) const {
    return wheel_speeds_rad_s - ik_ * (fk_ * wheel_speeds_rad_s);
  }

  const IkMatrix& ikMatrix() const { return ik_; }
  const FkMatrix& fkMatrix() const { return fk_; }
  const Wheels& wheels() const { return wheels_; }

 private:
  Wheels wheels_;
  IkMatrix ik_ = IkMatrix::Zero();
  FkMatrix fk_ = FkMatrix::Zero();
};

}  // namespace omni
