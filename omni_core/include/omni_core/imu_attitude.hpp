/// @file imu_attitude.hpp
/// @brief Roll and pitch from the accelerometer, Euler-angle rates from body
///        rates, and a tilt-compensated magnetometer heading (paper Sec. II.B,
///        eq. (6)-(11)), re-derived for the project's REP-103 / REP-145 frames.
///
/// Frames and conventions (the functions in namespace `omni` use these):
/// - Body frame FLU (REP-103): x forward, y left, z up.
/// - World frame ENU: x east, y north, z up; yaw counter-clockwise from +x
///   (east), so yaw = 0 faces east and yaw = +pi/2 faces true north.
/// - Attitude is ZYX Euler: R_world_body = Rz(yaw) * Ry(pitch) * Rx(roll).
///   With FLU axes a positive pitch turns +x towards -z, i.e. nose *down*.
/// - Accelerometer: specific force, REP-145: at rest it reads about
///   (0, 0, +9.81) m/s^2. Only its direction is used, so any unit works.
/// - Magnetometer: tesla. After calibration only the direction is used.
///
/// The paper writes eq. (6)-(11) in north-east-down world axes with a
/// forward-right-down (FRD) body. The mapping used throughout the project:
/// v_frd = (x, -y, -z) of v_flu; roll_frd = roll_flu; pitch_frd = -pitch_flu;
/// yaw_enu = pi/2 - yaw_ned (yaw_ned clockwise from north). The literal NED
/// forms live in paper/attitude_ned.hpp (namespace `omni::paper`) so tests
/// can check that mapping.
///
/// Nothing in this file allocates; all types are fixed size.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Roll and pitch of the body (ZYX Euler, FLU body), in radians.
struct TiltAngles {
  double roll_rad = 0.0;   ///< rotation about body x, in [-pi, pi)
  double pitch_rad = 0.0;  ///< rotation about body y (FLU: positive = nose down), in [-pi/2, pi/2]
};

/// Roll from the accelerometer, FLU body, REP-145 sign (eq. (7) re-derived).
///
/// Why: at rest the specific force is f = R^T (0, 0, g), i.e.
/// f = g * (-sin(pitch), cos(pitch) sin(roll), cos(pitch) cos(roll)) (the FLU
/// counterpart of eq. (6)). The ratio fy/fz is tan(roll); the two-argument
/// atan2 keeps the quadrant (eq. (7)'s one-argument arctan loses it beyond
/// +-90 deg) and never divides by zero.
/// Undefined at pitch = +-90 deg (fy = fz = 0); atan2(0, 0) then returns 0.
/// Valid only while the body is not accelerating (the sensor measures gravity
/// plus motion).
inline double rollFromAccel(const Eigen::Vector3d& accel_flu_m_s2) {
  return wrapToPi(std::atan2(accel_flu_m_s2.y(), accel_flu_m_s2.z()));
}

/// Pitch from the accelerometer, FLU body, REP-145 sign (eq. (8) re-derived):
/// pitch = atan2(-fx, sqrt(fy^2 + fz^2)), in [-pi/2, pi/2].
///
/// Why the sign: with FLU axes a nose-down pitch (positive about +y) tilts
/// the upward specific force towards -x, so fx = -g sin(pitch). The
/// denominator is >= 0, so the result is always in the ZYX principal range.
inline double pitchFromAccel(const Eigen::Vector3d& accel_flu_m_s2) {
  return std::atan2(-accel_flu_m_s2.x(), std::hypot(accel_flu_m_s2.y(), accel_flu_m_s2.z()));
}

/// Roll and pitch together (see rollFromAccel, pitchFromAccel).
inline TiltAngles tiltFromAccel(const Eigen::Vector3d& accel_flu_m_s2) {
  return TiltAngles{rollFromAccel(accel_flu_m_s2), pitchFromAccel(accel_flu_m_s2)};
}

/// Below this |cos(pitch)| the Euler-rate map is treated as singular
/// (|pitch| within about 0.057 deg of 90 deg).
inline constexpr double kEulerRateMinAbsCosPitch = 1e-3;

/// ZYX Euler-angle rates.
struct EulerRates {
  double roll_rate_rad_s = 0.0;   ///< d(roll)/dt [rad/s]
  double pitch_rate_rad_s = 0.0;  ///< d(pitch)/dt [rad/s]
  double yaw_rate_rad_s = 0.0;    ///< d(yaw)/dt [rad/s]
  /// True when |cos(pitch)| < kEulerRateMinAbsCosPitch: the map was evaluated
  /// with cos(pitch) clamped, so roll and yaw rates are bounded but not
  /// individually meaningful (gimbal lock).
  bool near_singularity = false;
};

/// Euler-angle (ZYX) rates from body angular rates (eq. (9), corrected).
///
/// [roll', pitch', yaw']^T = E(roll, pitch) * [p, q, r]^T with
///   E = [[1, sin(roll) tan(pitch), cos(roll) tan(pitch)],
///        [0, cos(roll),            -sin(roll)          ],
///        [0, sin(roll)/cos(pitch), cos(roll)/cos(pitch)]].
/// The paper prints the left-hand side as (theta, phi, psi) (first row
/// labelled theta-dot and without the dots); the first row is roll-dot (phi)
/// and the second pitch-dot (theta). The relation holds for any right-handed
/// body/world pair with R = Rz Ry Rx, so it applies to FLU/ENU unchanged
/// (p, q, r are the FLU gyro readings).
///
/// Guard: E has 1/cos(pitch); near pitch = +-90 deg roll and yaw rates are
/// not separately observable. There cos(pitch) is clamped to
/// +-kEulerRateMinAbsCosPitch (keeping its sign), which bounds the output by
/// about |omega| / 1e-3 and keeps it finite; `near_singularity` is set.
inline EulerRates eulerRatesFromBodyRates(const Eigen::Vector3d& body_rate_rad_s, double roll_rad,
                                          double pitch_rad) {
  const double sr = std::sin(roll_rad);
  const double cr = std::cos(roll_rad);
  const double sp = std::sin(pitch_rad);
  double cp = std::cos(pitch_rad);
  EulerRates out;
  if (std::abs(cp) < kEulerRateMinAbsCosPitch) {
    cp = std::copysign(kEulerRateMinAbsCosPitch, cp);
    out.near_singularity = true;
  }
  const double p = body_rate_rad_s.x();
  const double q = body_rate_rad_s.y();
  const double r = body_rate_rad_s.z();
  const double q_r = sr * q + cr * r;  // shared by rows 1 and 3
  out.roll_rate_rad_s = p + (sp / cp) * q_r;
  out.pitch_rate_rad_s = cr * q - sr * r;
  out.yaw_rate_rad_s = q_r / cp;
  return out;
}

/// Horizontal components (hx, hy) of a FLU body vector after removing roll
/// and pitch: h = Ry(pitch) Rx(roll) m, i.e. the vector in a frame with the
/// body's heading but level (see magneticYawFlu for why).
inline Eigen::Vector2d horizontalFieldFlu(const Eigen::Vector3d& mag_flu, double roll_rad,
                                          double pitch_rad) {
  const double sr = std::sin(roll_rad);
  const double cr = std::cos(roll_rad);
  const double sp = std::sin(pitch_rad);
  const double cp = std::cos(pitch_rad);
  return Eigen::Vector2d(mag_flu.x() * cp + mag_flu.y() * sr * sp + mag_flu.z() * cr * sp,
                         mag_flu.y() * cr - mag_flu.z() * sr);
}

/// Tilt-compensated magnetic heading in FLU/ENU, *without* declination:
/// the ENU yaw the body would have if magnetic north were true north.
///
/// Derivation. The Earth field in ENU is m_w = (H sin(D), H cos(D), -Z)
/// (horizontal H towards magnetic north, which lies D east of true north;
/// vertical Z positive downwards). The body reads m = R^T m_w =
/// Rx(roll)^T Ry(pitch)^T Rz(yaw)^T m_w. Undoing roll and pitch,
/// h = Ry(pitch) Rx(roll) m = Rz(yaw)^T m_w, gives
///   hx = mx cos(pitch) + my sin(roll) sin(pitch) + mz cos(roll) sin(pitch)
///   hy = my cos(roll) - mz sin(roll)
/// and (hx, hy) = H (cos(beta - yaw), sin(beta - yaw)) with beta = pi/2 - D
/// the ENU angle of magnetic north. Hence yaw = beta - atan2(hy, hx), i.e.
///   yaw_enu = pi/2 - D + atan2(mz sin(roll) - my cos(roll), hx).
/// This function returns that with D = 0. Under the FLU->FRD mapping the
/// atan2 here is exactly minus eq. (11) (corrected, docs/departures.md, eq. (11)),
/// as yaw_enu = pi/2 - yaw_ned requires.
inline double magneticYawFlu(const Eigen::Vector3d& mag_flu, double roll_rad, double pitch_rad) {
  const Eigen::Vector2d h = horizontalFieldFlu(mag_flu, roll_rad, pitch_rad);
  return wrapToPi(kPi / 2.0 + std::atan2(-h.y(), h.x()));
}

/// Magnetometer calibration and compass parameters. Validated by
/// TiltCompensatedCompass's constructor.
struct MagnetometerConfig {
  /// Magnetic declination D [rad], positive when magnetic north lies east of
  /// true north; in [-pi, pi]. Adds the true-north correction the paper omits.
  double declination_rad = 0.0;
  /// Hard-iron offset b [tesla], subtracted from the raw reading. Each
  /// component in [-0.01, 0.01] T (200x the Earth field; a larger value
  /// almost always means the offset was given in uT or gauss).
  Eigen::Vector3d hard_iron_offset_tesla = Eigen::Vector3d::Zero();
  /// Soft-iron correction S (dimensionless 3x3): m = S * (raw - b). Must be
  /// finite, det(S) > 0 (a reflection means swapped or flipped axes, which
  /// would reverse the heading) and condition number in [1, 100].
  Eigen::Matrix3d soft_iron_matrix = Eigen::Matrix3d::Identity();
  /// Below this horizontal field magnitude [tesla] the heading is reported
  /// invalid (near a magnetic pole, a saturated or disconnected sensor the
  /// horizontal direction is noise). In [0, 1e-3] T.
  double min_horizontal_field_tesla = 1e-6;
};

/// Result of one compass evaluation.
struct CompassHeading {
  double yaw_rad = 0.0;                 ///< ENU yaw of the body, true north = +pi/2, in [-pi, pi)
  double horizontal_field_tesla = 0.0;  ///< |(hx, hy)| after calibration and tilt removal [T]
  bool valid = false;                   ///< finite input and enough horizontal field
};

/// Tilt-compensated magnetometer heading in FLU/ENU with declination and
/// hard/soft-iron calibration (eq. (10)-(11), re-derived; see magneticYawFlu).
///
/// Calibration is applied before the heading formula because the formula
/// assumes the reading is the Earth field rotated into the body; hard iron
/// (fields of magnets on the robot) adds a constant b, soft iron (nearby
/// ferrous material, sensor gain and axis errors) distorts the sphere into an
/// ellipsoid, which S undoes.
class TiltCompensatedCompass {
 public:
  /// Upper limit for the soft-iron condition number (see MagnetometerConfig).
  static constexpr double kMaxSoftIronCondition = 100.0;
  /// Limit for each hard-iron offset component [T].
  static constexpr double kMaxHardIronTesla = 0.01;

  explicit TiltCompensatedCompass(const MagnetometerConfig& config) : cfg_(config) {
    requireInRange("declination_rad", cfg_.declination_rad, -kPi, Bound::kClosed, kPi,
                   Bound::kClosed);
    static const char* const kOffsetNames[3] = {
        "hard_iron_offset_tesla.x", "hard_iron_offset_tesla.y", "hard_iron_offset_tesla.z"};
    for (int i = 0; i < 3; ++i) {
      requireInRange(kOffsetNames[i], cfg_.hard_iron_offset_tesla(i), -kMaxHardIronTesla,
                     Bound::kClosed, kMaxHardIronTesla, Bound::kClosed);
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        requireFinite("soft_iron_matrix(" + std::to_string(r) + "," + std::to_string(c) + ")",
                      cfg_.soft_iron_matrix(r, c));
      }
    }
    const double det = cfg_.soft_iron_matrix.determinant();
    requireInRange("soft_iron_matrix determinant", det, 0.0, Bound::kOpen,
                   std::numeric_limits<double>::infinity(), Bound::kOpen);
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cfg_.soft_iron_matrix);
    // A copy on purpose: with a reference GCC 12 warns -Wmaybe-uninitialized
    // inside Eigen's fixed-size SVD.
    // NOLINTNEXTLINE(performance-unnecessary-copy-initialization)
    const Eigen::Vector3d sv = svd.singularValues();
    const double condition = sv(2) > 0.0 ? sv(0) / sv(2) : std::numeric_limits<double>::infinity();
    requireInRange("soft_iron_matrix condition number", condition, 1.0, Bound::kClosed,
                   kMaxSoftIronCondition, Bound::kClosed);
    requireInRange("min_horizontal_field_tesla", cfg_.min_horizontal_field_tesla, 0.0,
                   Bound::kClosed, 1e-3, Bound::kClosed);
  }

  /// Calibrated reading m = S * (raw - b) [T], FLU body.
  Eigen::Vector3d calibrate(const Eigen::Vector3d& raw_mag_flu_tesla) const {
    return cfg_.soft_iron_matrix * (raw_mag_flu_tesla - cfg_.hard_iron_offset_tesla);
  }

  /// ENU yaw from a raw FLU magnetometer reading and the current roll and
  /// pitch (e.g. from tiltFromAccel): yaw = wrap(magneticYawFlu(m) - D).
  CompassHeading heading(const Eigen::Vector3d& raw_mag_flu_tesla, double roll_rad,
                         double pitch_rad) const {
    CompassHeading out;
    const Eigen::Vector3d m = calibrate(raw_mag_flu_tesla);
    if (!m.allFinite() || !std::isfinite(roll_rad) || !std::isfinite(pitch_rad)) {
      out.yaw_rad = std::numeric_limits<double>::quiet_NaN();
      out.horizontal_field_tesla = std::numeric_limits<double>::quiet_NaN();
      return out;
    }
    const Eigen::Vector2d h = horizontalFieldFlu(m, roll_rad, pitch_rad);
    out.horizontal_field_tesla = h.norm();
    // yaw_enu = pi/2 - D + atan2(-hy, hx)  (derivation at magneticYawFlu)
    out.yaw_rad = wrapToPi(kPi / 2.0 - cfg_.declination_rad + std::atan2(-h.y(), h.x()));
    out.valid = out.horizontal_field_tesla >= cfg_.min_horizontal_field_tesla &&
                out.horizontal_field_tesla > 0.0;
    return out;
  }

  /// Convenience: roll and pitch from the accelerometer, then heading().
  CompassHeading heading(const Eigen::Vector3d& raw_mag_flu_tesla,
                         const Eigen::Vector3d& accel_flu_m_s2) const {
    const TiltAngles tilt = tiltFromAccel(accel_flu_m_s2);
    return heading(raw_mag_flu_tesla, tilt.roll_rad, tilt.pitch_rad);
  }

  const MagnetometerConfig& config() const { return cfg_; }

 private:
  MagnetometerConfig cfg_;
};

}  // namespace omni
