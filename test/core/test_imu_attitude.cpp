// Tests for omni_core/imu_attitude.hpp: accelerometer tilt, Euler rates,
// tilt-compensated compass (FLU/ENU) and the paper's NED forms (eq. (6)-(11)).
//
// Readings are synthesised independently of the code under test: the body
// attitude is built with Eigen::AngleAxisd as R = Rz(yaw) Ry(pitch) Rx(roll)
// (body FLU -> world ENU) and the sensor sees world vectors rotated by R^T.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "omni_core/angles.hpp"
#include "omni_core/imu_attitude.hpp"
#include "omni_core/paper/attitude_ned.hpp"

namespace {

using omni::degToRad;
using omni::kPi;

constexpr double kG_m_s2 = 9.80665;
constexpr double kField_tesla = 50e-6;

Eigen::Matrix3d rotationZyx(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// REP-145 accelerometer at rest: specific force, +g up in the world.
Eigen::Vector3d accelFlu(const Eigen::Matrix3d& r_world_body) {
  return r_world_body.transpose() * Eigen::Vector3d(0.0, 0.0, kG_m_s2);
}

/// Earth field in ENU: horizontal part towards magnetic north (declination
/// east of true north), inclination below the horizon.
Eigen::Vector3d earthFieldEnu(double inclination_rad, double declination_rad) {
  const double h = kField_tesla * std::cos(inclination_rad);
  return Eigen::Vector3d(h * std::sin(declination_rad), h * std::cos(declination_rad),
                         -kField_tesla * std::sin(inclination_rad));
}

/// FLU body vector -> FRD body vector.
Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v) {
  return Eigen::Vector3d(v.x(), -v.y(), -v.z());
}

omni::TiltCompensatedCompass plainCompass(double declination_rad = 0.0) {
  omni::MagnetometerConfig c;
  c.declination_rad = declination_rad;
  return omni::TiltCompensatedCompass(c);
}

// ----------------------------------------------------------------- tilt -----

TEST(ImuAttitudeTilt, LevelAtRestIsZero) {
  const omni::TiltAngles t = omni::tiltFromAccel(Eigen::Vector3d(0.0, 0.0, kG_m_s2));
  EXPECT_DOUBLE_EQ(t.roll_rad, 0.0);
  EXPECT_DOUBLE_EQ(t.pitch_rad, 0.0);
}

TEST(ImuAttitudeTilt, Roll30DegAboutX) {
  // Rolled +30 deg about x (left side up): gravity's reaction appears on +y:
  // f = g (0, sin 30, cos 30) = (0, 4.903325, 8.4928...).
  const Eigen::Vector3d f(0.0, kG_m_s2 * 0.5, kG_m_s2 * std::sqrt(3.0) / 2.0);
  const omni::TiltAngles t = omni::tiltFromAccel(f);
  EXPECT_NEAR(t.roll_rad, degToRad(30.0), 1e-15);
  EXPECT_NEAR(t.pitch_rad, 0.0, 1e-15);
}

TEST(ImuAttitudeTilt, Pitch20DegNoseDownAboutY) {
  // FLU pitch +20 deg (nose down): f = g (-sin 20, 0, cos 20).
  const Eigen::Vector3d f(-kG_m_s2 * std::sin(degToRad(20.0)), 0.0,
                          kG_m_s2 * std::cos(degToRad(20.0)));
  EXPECT_NEAR(omni::pitchFromAccel(f), degToRad(20.0), 1e-15);
  EXPECT_NEAR(omni::rollFromAccel(f), 0.0, 1e-15);
}

TEST(ImuAttitudeTilt, UpsideDownAndBeyond90DegRollKeepQuadrant) {
  // Roll 120 deg: f = g (0, sin 120, cos 120); the one-argument arctan of
  // eq. (7) would give -60 deg.
  const double roll = degToRad(120.0);
  const Eigen::Vector3d f(0.0, kG_m_s2 * std::sin(roll), kG_m_s2 * std::cos(roll));
  EXPECT_NEAR(omni::rollFromAccel(f), roll, 1e-14);
  // Upside down: f = (0, 0, -g) -> roll = +-180 deg, wrapped to -pi.
  EXPECT_NEAR(std::abs(omni::rollFromAccel(Eigen::Vector3d(0.0, 0.0, -kG_m_s2))), kPi, 1e-15);
}

TEST(ImuAttitudeTilt, ScaleInvariantAndFreeFallIsFinite) {
  const Eigen::Vector3d f = accelFlu(rotationZyx(0.3, -0.4, 1.0));
  EXPECT_NEAR(omni::rollFromAccel(f * 1e-3), 0.3, 1e-14);
  EXPECT_NEAR(omni::pitchFromAccel(f * 1e3), -0.4, 1e-14);
  const omni::TiltAngles t = omni::tiltFromAccel(Eigen::Vector3d::Zero());
  EXPECT_TRUE(std::isfinite(t.roll_rad));
  EXPECT_TRUE(std::isfinite(t.pitch_rad));
}

// ------------------------------------------------------------ euler rates ---

TEST(ImuAttitudeEulerRates, LevelBodyRatesAreEulerRates) {
  const omni::EulerRates e =
      omni::eulerRatesFromBodyRates(Eigen::Vector3d(0.1, -0.2, 0.3), 0.0, 0.0);
  EXPECT_DOUBLE_EQ(e.roll_rate_rad_s, 0.1);  // first row is roll-dot (paper labels it theta)
  EXPECT_DOUBLE_EQ(e.pitch_rate_rad_s, -0.2);
  EXPECT_DOUBLE_EQ(e.yaw_rate_rad_s, 0.3);
  EXPECT_FALSE(e.near_singularity);
}

TEST(ImuAttitudeEulerRates, HandDerivedRolled90) {
  // Roll 90 deg, pitch 0: a body z rate r becomes a pitch rate of -r
  // (row 2: cos(roll) q - sin(roll) r) and no yaw rate (row 3: cos(roll) r).
  const omni::EulerRates e =
      omni::eulerRatesFromBodyRates(Eigen::Vector3d(0.0, 0.0, 0.5), kPi / 2.0, 0.0);
  EXPECT_NEAR(e.roll_rate_rad_s, 0.0, 1e-15);
  EXPECT_NEAR(e.pitch_rate_rad_s, -0.5, 1e-15);
  EXPECT_NEAR(e.yaw_rate_rad_s, 0.0, 1e-15);
}

TEST(ImuAttitudeEulerRates, HandDerivedPitched45) {
  // Roll 0, pitch 45 deg, body r = 1: yaw-dot = 1/cos45 = sqrt2, roll-dot = tan45 = 1.
  const omni::EulerRates e =
      omni::eulerRatesFromBodyRates(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0, kPi / 4.0);
  EXPECT_NEAR(e.roll_rate_rad_s, 1.0, 1e-15);
  EXPECT_NEAR(e.pitch_rate_rad_s, 0.0, 1e-15);
  EXPECT_NEAR(e.yaw_rate_rad_s, std::sqrt(2.0), 1e-15);
}

/// Known attitude trajectory and its analytic angle derivatives.
struct Trajectory {
  static double roll(double t) { return 0.6 * std::sin(1.1 * t) + 0.1; }
  static double pitch(double t) { return 0.5 * std::sin(0.7 * t + 0.2); }
  static double yaw(double t) { return 2.0 * std::sin(0.5 * t) + 0.3 * t; }
  static double rollDot(double t) { return 0.66 * std::cos(1.1 * t); }
  static double pitchDot(double t) { return 0.35 * std::cos(0.7 * t + 0.2); }
  static double yawDot(double t) { return std::cos(0.5 * t) + 0.3; }
  static Eigen::Matrix3d rot(double t) { return rotationZyx(roll(t), pitch(t), yaw(t)); }
};

TEST(ImuAttitudeEulerRates, MatchFiniteDifferencesOfKnownTrajectory) {
  // Body rates come from central differences of the rotation matrix:
  // [omega]x = R^T dR/dt. Euler rates must then equal the analytic angle
  // derivatives. Central-difference error ~h^2 * |R'''| ~ 1e-10 at h = 1e-5,
  // round-off ~eps/h ~ 1e-11; tolerance 1e-8.
  const double h = 1e-5;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.05 * k;
    SCOPED_TRACE("t = " + std::to_string(t));
    const Eigen::Matrix3d r = Trajectory::rot(t);
    const Eigen::Matrix3d r_dot = (Trajectory::rot(t + h) - Trajectory::rot(t - h)) / (2.0 * h);
    const Eigen::Matrix3d w = r.transpose() * r_dot;
    const Eigen::Vector3d body_rate(0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)),
                                    0.5 * (w(1, 0) - w(0, 1)));
    const omni::EulerRates e =
        omni::eulerRatesFromBodyRates(body_rate, Trajectory::roll(t), Trajectory::pitch(t));
    EXPECT_NEAR(e.roll_rate_rad_s, Trajectory::rollDot(t), 1e-8);
    EXPECT_NEAR(e.pitch_rate_rad_s, Trajectory::pitchDot(t), 1e-8);
    EXPECT_NEAR(e.yaw_rate_rad_s, Trajectory::yawDot(t), 1e-8);
    EXPECT_FALSE(e.near_singularity);

    // Same kinematics in the paper's FRD/NED frame: body rates (p, -q, -r),
    // angles (roll, -pitch, pi/2 - yaw) -> rates (roll', -pitch', -yaw').
    const omni::EulerRates n = omni::eulerRatesFromBodyRates(
        fluToFrd(body_rate), Trajectory::roll(t), -Trajectory::pitch(t));
    EXPECT_NEAR(n.roll_rate_rad_s, Trajectory::rollDot(t), 1e-8);
    EXPECT_NEAR(n.pitch_rate_rad_s, -Trajectory::pitchDot(t), 1e-8);
    EXPECT_NEAR(n.yaw_rate_rad_s, -Trajectory::yawDot(t), 1e-8);
  }
}

TEST(ImuAttitudeEulerRates, GuardNearPitch90IsFiniteAndFlagged) {
  const Eigen::Vector3d w(0.1, 0.2, 0.3);
  for (double pitch : {kPi / 2.0, -kPi / 2.0, kPi / 2.0 - 1e-9, kPi / 2.0 + 1e-12}) {
    SCOPED_TRACE("pitch = " + std::to_string(pitch));
    const omni::EulerRates e = omni::eulerRatesFromBodyRates(w, 0.4, pitch);
    EXPECT_TRUE(e.near_singularity);
    EXPECT_TRUE(std::isfinite(e.roll_rate_rad_s));
    EXPECT_TRUE(std::isfinite(e.yaw_rate_rad_s));
    const double bound = w.norm() / omni::kEulerRateMinAbsCosPitch * (1.0 + 1e-12) + w.norm();
    EXPECT_LE(std::abs(e.roll_rate_rad_s), bound);
    EXPECT_LE(std::abs(e.yaw_rate_rad_s), bound);
    // Row 2 has no 1/cos(pitch) and stays exact.
    EXPECT_NEAR(e.pitch_rate_rad_s, std::cos(0.4) * 0.2 - std::sin(0.4) * 0.3, 1e-15);
  }
  // Just outside the guard band nothing is clamped.
  EXPECT_FALSE(omni::eulerRatesFromBodyRates(w, 0.4, degToRad(89.9)).near_singularity);
}

// ---------------------------------------------------------------- compass ---

TEST(ImuAttitudeCompass, LevelFacingEachCardinalDirection) {
  // Level, inclination 60 deg, no declination. Facing true north (ENU yaw
  // +90 deg) the field is all along +x and down: m = (H, 0, -Z).
  const omni::TiltCompensatedCompass compass = plainCompass();
  const double h = kField_tesla * 0.5;
  const double z = kField_tesla * std::sqrt(3.0) / 2.0;
  EXPECT_NEAR(compass.heading(Eigen::Vector3d(h, 0.0, -z), 0.0, 0.0).yaw_rad, kPi / 2.0, 1e-15);
  // Facing east (yaw 0): north is to the left (+y).
  EXPECT_NEAR(compass.heading(Eigen::Vector3d(0.0, h, -z), 0.0, 0.0).yaw_rad, 0.0, 1e-15);
  // Facing west (yaw 180 deg): north is to the right (-y).
  EXPECT_NEAR(std::abs(compass.heading(Eigen::Vector3d(0.0, -h, -z), 0.0, 0.0).yaw_rad), kPi,
              1e-15);
  // Facing south (yaw -90 deg): north is behind (-x).
  EXPECT_NEAR(compass.heading(Eigen::Vector3d(-h, 0.0, -z), 0.0, 0.0).yaw_rad, -kPi / 2.0, 1e-15);
}

TEST(ImuAttitudeCompass, DeclinationShiftsTrueHeading) {
  // Declination +10 deg (magnetic north 10 deg east of true north). Facing
  // magnetic north the ENU yaw is 90 - 10 = 80 deg.
  const omni::TiltCompensatedCompass compass = plainCompass(degToRad(10.0));
  const omni::CompassHeading c = compass.heading(Eigen::Vector3d(25e-6, 0.0, -43e-6), 0.0, 0.0);
  EXPECT_NEAR(c.yaw_rad, degToRad(80.0), 1e-15);
  EXPECT_TRUE(c.valid);
  EXPECT_NEAR(c.horizontal_field_tesla, 25e-6, 1e-20);
}

TEST(ImuAttitudeCompass, TiltWithoutCompensationWouldBeWrong) {
  // Facing north with the nose 40 deg up (FLU pitch -40 deg), inclination
  // 60 deg: mx = B (cos60 cos40 - sin60 sin40) = B cos100 < 0, so the raw
  // horizontal axes point "south"; the compensated heading is still north.
  const double pitch = degToRad(-40.0);
  const Eigen::Matrix3d r = rotationZyx(0.0, pitch, kPi / 2.0);
  const Eigen::Vector3d m = r.transpose() * earthFieldEnu(degToRad(60.0), 0.0);
  const omni::TiltCompensatedCompass compass = plainCompass();
  EXPECT_NEAR(m.x(), kField_tesla * std::cos(degToRad(100.0)), 1e-18);
  EXPECT_NEAR(compass.heading(m, 0.0, 0.0).yaw_rad, -kPi / 2.0, 1e-12);  // uncompensated
  EXPECT_NEAR(compass.heading(m, 0.0, pitch).yaw_rad, kPi / 2.0, 1e-14);
  EXPECT_NEAR(compass.heading(m, accelFlu(r)).yaw_rad, kPi / 2.0, 1e-14);
}

TEST(ImuAttitudeCompass, HardAndSoftIronCorrection) {
  // True field in the body, then distorted: raw = A m + b with a non-
  // symmetric A (scale, cross-coupling, small rotation). The compass with
  // S = A^-1 and offset b recovers m exactly and the heading with it.
  Eigen::Matrix3d a;
  a << 1.20, 0.05, -0.02, 0.03, 0.85, 0.04, -0.01, 0.06, 1.05;
  const Eigen::Vector3d b(12e-6, -30e-6, 7e-6);
  omni::MagnetometerConfig cfg;
  cfg.hard_iron_offset_tesla = b;
  cfg.soft_iron_matrix = a.inverse();
  cfg.declination_rad = degToRad(-3.0);
  const omni::TiltCompensatedCompass calibrated(cfg);
  const omni::TiltCompensatedCompass uncalibrated = plainCompass(degToRad(-3.0));
  double worst_uncalibrated_rad = 0.0;
  for (int k = 0; k < 36; ++k) {
    const double yaw = degToRad(-180.0 + 10.0 * k);
    SCOPED_TRACE("yaw_deg = " + std::to_string(omni::radToDeg(yaw)));
    const Eigen::Matrix3d r = rotationZyx(degToRad(12.0), degToRad(-8.0), yaw);
    const Eigen::Vector3d m = r.transpose() * earthFieldEnu(degToRad(60.0), degToRad(-3.0));
    const Eigen::Vector3d raw = a * m + b;
    EXPECT_LT((calibrated.calibrate(raw) - m).norm(), 1e-18);
    const omni::CompassHeading c = calibrated.heading(raw, accelFlu(r));
    EXPECT_TRUE(c.valid);
    EXPECT_NEAR(omni::angleDifference(c.yaw_rad, yaw), 0.0, 1e-9);
    worst_uncalibrated_rad = std::max(
        worst_uncalibrated_rad,
        std::abs(omni::angleDifference(uncalibrated.heading(raw, accelFlu(r)).yaw_rad, yaw)));
  }
  // Sanity: the distortion matters (a 30 uT offset on a 25 uT horizontal field).
  EXPECT_GT(worst_uncalibrated_rad, degToRad(20.0));
}

TEST(ImuAttitudeCompass, ConstructionValidatesParameters) {
  auto make = [](auto mutate) {
    omni::MagnetometerConfig c;
    mutate(c);
    return omni::TiltCompensatedCompass(c);
  };
  auto message = [&](auto mutate) -> std::string {
    try {
      make(mutate);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NO_THROW(make([](omni::MagnetometerConfig&) {}));
  const std::string decl = message([](omni::MagnetometerConfig& c) { c.declination_rad = 4.0; });
  EXPECT_NE(decl.find("declination_rad"), std::string::npos) << decl;
  EXPECT_NE(decl.find('4'), std::string::npos) << decl;
  // 30 (uT given as tesla) is rejected.
  const std::string off =
      message([](omni::MagnetometerConfig& c) { c.hard_iron_offset_tesla.y() = 30.0; });
  EXPECT_NE(off.find("hard_iron_offset_tesla.y"), std::string::npos) << off;
  EXPECT_NE(off.find("[-0.01, 0.01]"), std::string::npos) << off;
  const std::string refl = message([](omni::MagnetometerConfig& c) {
    c.soft_iron_matrix = Eigen::Vector3d(1, -1, 1).asDiagonal();
  });
  EXPECT_NE(refl.find("determinant"), std::string::npos) << refl;
  const std::string cond = message([](omni::MagnetometerConfig& c) {
    c.soft_iron_matrix = Eigen::Vector3d(1000.0, 1.0, 1.0).asDiagonal();
  });
  EXPECT_NE(cond.find("condition number"), std::string::npos) << cond;
  const std::string nan = message([](omni::MagnetometerConfig& c) {
    c.soft_iron_matrix(1, 2) = std::numeric_limits<double>::quiet_NaN();
  });
  EXPECT_NE(nan.find("soft_iron_matrix(1,2)"), std::string::npos) << nan;
  EXPECT_FALSE(
      message([](omni::MagnetometerConfig& c) { c.min_horizontal_field_tesla = -1.0; }).empty());
}

TEST(ImuAttitudeCompass, DegenerateInputIsInvalid) {
  const omni::TiltCompensatedCompass compass = plainCompass();
  // Field straight down (magnetic pole): no horizontal direction.
  EXPECT_FALSE(compass.heading(Eigen::Vector3d(0.0, 0.0, -50e-6), 0.0, 0.0).valid);
  const omni::CompassHeading nan = compass.heading(
      Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), 0.0, 0.0);
  EXPECT_FALSE(nan.valid);
}

// -------------------------------------------------------- paper NED forms ---

TEST(ImuAttitudePaper, Eq6AtRestAndPrintedSignOfEq8) {
  // Eq. (6) at rest: f = (0, 0, -g) in FRD; the FLU REP-145 reading maps to it.
  const Eigen::Vector3d f_frd = fluToFrd(Eigen::Vector3d(0.0, 0.0, kG_m_s2));
  EXPECT_DOUBLE_EQ(f_frd.z(), -kG_m_s2);
  EXPECT_DOUBLE_EQ(omni::paper::rollNed(f_frd), 0.0);
  EXPECT_DOUBLE_EQ(omni::paper::pitchNed(f_frd), 0.0);
  // Nose up 20 deg in NED: eq. (6) gives fx = g sin(20 deg) > 0.
  const double th = degToRad(20.0);
  const Eigen::Vector3d up(kG_m_s2 * std::sin(th), 0.0, -kG_m_s2 * std::cos(th));
  EXPECT_NEAR(omni::paper::pitchNed(up), th, 1e-15);
  // Eq. (8) as printed returns minus the pitch for eq. (6) input.
  EXPECT_NEAR(omni::paper::pitchNedAsPrinted(up), -th, 1e-15);
}

TEST(ImuAttitudePaper, Eq7AsPrintedLosesQuadrantBeyond90) {
  const double roll = degToRad(150.0);
  const Eigen::Vector3d f(0.0, -kG_m_s2 * std::sin(roll), -kG_m_s2 * std::cos(roll));  // eq. (6)
  EXPECT_NEAR(omni::paper::rollNed(f), roll, 1e-14);
  EXPECT_NEAR(omni::paper::rollNedAsPrinted(f), roll - kPi, 1e-14);
}

// ---------------------------------------------- randomised property test ---

TEST(ImuAttitudeProperty, RandomAttitudesRecoveredInFluAndAgreeWithPaperNed) {
  const unsigned seed = 20190917u;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> tilt(degToRad(-60.0), degToRad(60.0));
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  const double inclination = degToRad(60.0);
  const double declination = degToRad(4.5);
  const omni::TiltCompensatedCompass compass = plainCompass(declination);
  const Eigen::Vector3d field_enu = earthFieldEnu(inclination, declination);
  // The same field in NED (north, east, down), for eq. (6)/(10) style synthesis.
  const Eigen::Vector3d field_ned(field_enu.y(), field_enu.x(), -field_enu.z());

  for (int i = 0; i < 2000; ++i) {
    const double roll = tilt(rng);
    const double pitch = tilt(rng);
    const double yaw = heading(rng);
    std::ostringstream trace;
    trace.precision(17);
    trace << "seed " << seed << " sample " << i << ": roll " << roll << " pitch " << pitch
          << " yaw " << yaw;
    SCOPED_TRACE(trace.str());

    const Eigen::Matrix3d r = rotationZyx(roll, pitch, yaw);
    const Eigen::Vector3d f = accelFlu(r);
    const Eigen::Vector3d m = r.transpose() * field_enu;

    // FLU/ENU functions recover the attitude.
    const omni::TiltAngles t = omni::tiltFromAccel(f);
    EXPECT_NEAR(t.roll_rad, roll, 1e-9);
    EXPECT_NEAR(t.pitch_rad, pitch, 1e-9);
    const omni::CompassHeading c = compass.heading(m, t.roll_rad, t.pitch_rad);
    EXPECT_TRUE(c.valid);
    EXPECT_NEAR(omni::angleDifference(c.yaw_rad, yaw), 0.0, 1e-9);

    // The frame mapping itself: the FRD readings equal eq. (6) and the
    // body-from-NED rotation with the mapped angles.
    const double roll_ned = roll;
    const double pitch_ned = -pitch;
    const double yaw_ned = omni::wrapToPi(kPi / 2.0 - yaw);
    const Eigen::Matrix3d r_ned = rotationZyx(roll_ned, pitch_ned, yaw_ned);
    const Eigen::Vector3d f_frd = fluToFrd(f);
    const Eigen::Vector3d m_frd = fluToFrd(m);
    const Eigen::Vector3d eq6 =
        kG_m_s2 * Eigen::Vector3d(std::sin(pitch_ned), -std::cos(pitch_ned) * std::sin(roll_ned),
                                  -std::cos(pitch_ned) * std::cos(roll_ned));
    EXPECT_LT((f_frd - eq6).norm(), 1e-12);
    EXPECT_LT((m_frd - r_ned.transpose() * field_ned).norm(), 1e-18);

    // Paper NED formulas on the mapped readings agree under the mapping.
    const double roll_p = omni::paper::rollNed(f_frd);
    const double pitch_p = omni::paper::pitchNed(f_frd);
    EXPECT_NEAR(roll_p, roll_ned, 1e-9);
    EXPECT_NEAR(pitch_p, pitch_ned, 1e-9);
    EXPECT_NEAR(omni::paper::rollNedAsPrinted(f_frd), roll_ned, 1e-9);     // |roll| < 90 here
    EXPECT_NEAR(omni::paper::pitchNedAsPrinted(f_frd), -pitch_ned, 1e-9);  // printed sign flip
    const double magnetic_yaw_ned = omni::paper::yawNed(m_frd, roll_p, pitch_p);
    EXPECT_NEAR(omni::angleDifference(magnetic_yaw_ned + declination, yaw_ned), 0.0, 1e-9);
    EXPECT_NEAR(
        omni::angleDifference(omni::paper::nedYawToEnu(magnetic_yaw_ned + declination), yaw), 0.0,
        1e-9);
    // Without declination the FLU formula is minus eq. (11) plus pi/2.
    EXPECT_NEAR(omni::angleDifference(omni::magneticYawFlu(m, roll, pitch),
                                      omni::paper::nedYawToEnu(magnetic_yaw_ned)),
                0.0, 1e-9);
    if (HasFailure()) break;  // one traced failure is enough
  }
}

}  // namespace
