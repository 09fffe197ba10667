/// @file calibration.hpp
/// @brief A robot's calibration (the output of `omni calibrate`,
///        docs/calibration.md): the systematic errors of its follower
///        encoders and IMU, each with its 1-sigma uncertainty, and how the
///        host applies them. No ROS.
///
/// What the file holds is what the calibration data can observe:
/// - per follower: its effective diameter (slip included), its rolling
///   direction and its lever arm (p x u)_z about base_link. The contact's
///   position *along* its rolling direction does not change any reading of a
///   rigid planar body and is kept from robot.yaml.
/// - the z-gyro scale factor (measured / true);
/// - the accelerometer's apparent level at rest on a level floor (mounting
///   tilt, bias and cross-axis terms together: on a level floor they cannot
///   be told apart);
/// - the magnetometer's horizontal hard-iron offset and 2x2 soft-iron
///   correction from a level spin (the vertical offset needs the robot
///   tilted, which a floor robot cannot do).
#pragma once

#include <array>
#include <string>

#include "omni_core/follower_odometry.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace host {

/// A value and its 1-sigma uncertainty, in the same unit.
struct Estimate {
  double value = 0.0;
  double sigma = 0.0;  ///< >= 0
};

/// What the data observe of one follower encoder (base_link, REP-103).
struct FollowerCalibration {
  Estimate diameter_m{0.058, 0.0};  ///< effective wheel diameter [m]: metres per count = pi D / cpr
  Estimate direction_rad{};         ///< rolling direction, atan2(u_y, u_x) [rad]
  Estimate lever_arm_m{};           ///< (p x u)_z [m]: contact point p, rolling direction u
};

/// Calibration of one robot.
struct Calibration {
  std::string file;          ///< where it was read from (messages), empty if built in code
  std::string created_utc;   ///< ISO 8601, e.g. "2026-12-15T06:30:00Z"
  std::string robot_file;    ///< robot.yaml the host believed while calibrating
  std::string backend;       ///< "sim" or "serial"
  std::string measurements;  ///< "simulator ground truth", "typed in", or the --measurements file

  /// Follower geometry of robot.yaml the fit started from: a file whose
  /// nominal geometry differs from the robot.yaml it is applied to is refused.
  FollowerLayout nominal_followers{};

  std::array<FollowerCalibration, 3> followers{};
  Estimate gyro_z_scale{1.0, 0.0};  ///< measured / true z rate [-]
  Estimate accel_roll_rad{};        ///< apparent roll of the accelerometer at rest [rad]
  Estimate accel_pitch_rad{};       ///< apparent pitch at rest [rad] (FLU, nose down +)

  bool mag_calibrated = false;                      ///< false: no spin data, terms below unused
  std::array<Estimate, 2> mag_hard_iron_t{};        ///< horizontal offset x, y [T]
  std::array<double, 4> mag_soft_iron{1, 0, 0, 1};  ///< row-major 2x2: m = S (raw - b)
  std::array<double, 4> mag_soft_iron_sigma{};      ///< 1-sigma of each element of S [-]

  // How well the fit explains its data, and the validation.
  double residual_position_rms_m = 0.0;   ///< at the measurement points [m]
  double residual_heading_rms_rad = 0.0;  ///< at the measurement points [rad]
  double routine_duration_s = 0.0;        ///< robot time of the calibration routine [s]
  double validation_duration_s = 0.0;     ///< robot time of the UMBmark validation [s]
  double umbmark_before_m = 0.0;          ///< E_max,syst with robot.yaml's values [m]
  double umbmark_after_m = 0.0;           ///< E_max,syst with the calibrated values [m]
};

/// The calibration that changes nothing: robot.yaml's follower geometry,
/// scale 1, level 0, no magnetometer terms, zero sigmas.
Calibration nominalCalibration(const HostConfig& host);

/// Reads a calibration file and checks it against the robot the host
/// believes (its nominal follower geometry must equal host.followers).
/// Throws config::ConfigError "FILE:LINE:COL: key 'a.b' = VALUE: ..." for a
/// missing file, a missing, unknown or duplicate key, a value out of range
/// and a mismatched robot.
Calibration loadCalibration(const std::string& path, const HostConfig& host);
/// The same for the file's text (`name` stands for the file in messages).
Calibration parseCalibration(const std::string& text, const std::string& name,
                             const HostConfig& host);

/// The YAML text of a calibration file: every value with its unit in the
/// key name, the date, the robot, the residuals and the validation.
/// Throws config::ConfigError naming the key if the text would not read back
/// (a value not finite or out of parseCalibration's ranges).
std::string formatCalibration(const Calibration& calibration);

/// Applies the calibration to the host's configuration: follower geometry of
/// the estimator, gyro_z_scale, accelerometer level and magnetometer terms.
/// Validates the result (throws std::invalid_argument naming the key).
void applyCalibration(const Calibration& calibration, HostConfig& host);

/// Follower geometry with the calibrated diameter, direction and lever arm;
/// the position along the rolling direction is kept from `nominal`.
FollowerEncoderGeometry calibratedFollower(const FollowerEncoderGeometry& nominal,
                                           const FollowerCalibration& c);
/// The observable parameters of a follower geometry (sigmas zero).
FollowerCalibration observableFollower(const FollowerEncoderGeometry& geometry);

/// The front ends' one way in (`omni run --calibration`, omni_driver's
/// ~calibration_file, `omni mcu-emulator --calibration`): loadCalibration()
/// then applyCalibration(); an empty path changes nothing. Every error is a
/// config::ConfigError (a std::runtime_error) naming the file and the key.
void applyCalibrationFile(const std::string& path, HostConfig& host);

}  // namespace host
}  // namespace omni
