/// @file calibration_fit.hpp
/// @brief Batch estimation of a robot's systematic sensor errors from a
///        recorded calibration routine (docs/calibration.md): follower
///        encoder diameters, rolling directions and lever arms and the z-gyro
///        scale by a weighted Levenberg-Marquardt fit of the replayed
///        odometry to measured poses; the accelerometer's apparent level
///        from standstill; the magnetometer's horizontal hard/soft iron from
///        an ellipse fit over level spins. Every estimate has a 1-sigma
///        uncertainty from the fit's covariance. No ROS; batch code (it
///        allocates), never on an update path.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "omni_core/se2.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"

namespace omni {
namespace host {

/// What the fit needs of one sensor sample, as the drive loop saw it.
struct RecordedSample {
  double stamp_s = 0.0;                                        ///< robot clock [s]
  std::array<std::uint32_t, kNumFollowers> follower_counts{};  ///< raw counters
  bool imu_valid = false;
  ImuReading imu{};
  bool held_still = false;  ///< the drive loop told the estimator the robot was held still
};

/// A pose measured while the robot stood still after `sample_index`.
struct MeasuredPose {
  std::size_t sample_index = 0;
  Pose2 pose{};  ///< where the robot really was, in the routine's start frame
};

/// Samples [first, last] of one level spin in place (for the magnetometer).
struct SampleRange {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// A recorded calibration routine.
struct CalibrationRecord {
  std::vector<RecordedSample> samples;
  /// points[0] is the start (the odometry's origin); the fit predicts each
  /// later point from the one before it, as the drive loop reset its
  /// odometry to every measured pose.
  std::vector<MeasuredPose> points;
  std::vector<SampleRange> spins;  ///< level spins, for the magnetometer
  SampleRange standstill{};        ///< held still, for the accelerometer level
};

struct FitOptions {
  double position_sigma_m = 0.001;    ///< prior sigma of a measured position [m]
  double heading_sigma_rad = 0.0017;  ///< prior sigma of a measured heading [rad] (0.1 deg)
  int max_iterations = 30;
};

/// Residuals of one segment (measured minus predicted), start frame.
struct SegmentResidual {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dyaw_rad = 0.0;  ///< heading of the driving estimator (gyro_weight as configured)
  double dyaw_followers_rad = 0.0;  ///< heading from the followers alone
};

struct FitResult {
  Calibration calibration;  ///< fitted values and sigmas; metadata left to the caller
  int iterations = 0;
  bool converged = false;
  std::vector<SegmentResidual> residuals;          ///< after the fit, one per segment
  std::vector<SegmentResidual> residuals_nominal;  ///< with robot.yaml's values
  double mag_residual_rms_t = 0.0;                 ///< ellipse fit, radial [T]
  std::size_t mag_samples = 0;
};

/// Fits the follower geometry and the z-gyro scale (10 parameters), the
/// accelerometer level and the magnetometer terms. Throws
/// std::invalid_argument when the record cannot determine them (too few
/// segments, an index out of range, a singular fit), naming what is missing.
FitResult fitCalibration(const HostConfig& nominal, const CalibrationRecord& record,
                         const FitOptions& options = {});

/// The accelerometer's apparent level: roll and pitch of the mean reading
/// over rec.standstill, sigmas from the standard error of the mean, into
/// cal.accel_roll_rad / accel_pitch_rad. Throws std::invalid_argument with
/// fewer than 10 readings.
void fitAccelerometerLevel(const CalibrationRecord& rec, Calibration& cal);

/// The magnetometer's horizontal hard iron (the ellipse's centre, with
/// sigmas) and 2x2 soft-iron correction (area kept) from the readings of
/// rec.spins: fits |W (m - c)| = 1. Sets cal.mag_calibrated; with fewer
/// than 50 readings it stays false. Returns the readings used; the radial
/// residual rms [T] goes to *residual_rms_t if given.
std::size_t fitMagnetometer(const CalibrationRecord& rec, Calibration& cal,
                            double* residual_rms_t = nullptr);

/// Replays the record through the host's PoseEstimator with `host`'s
/// values, resetting to every measured pose as the drive loop did, and
/// returns each segment's residual (the followers-only heading from a
/// second estimator with gyro_weight 0). The live drive loop makes the same
/// PoseEstimator calls (BaseController::update), which a test checks.
std::vector<SegmentResidual> replayResiduals(const HostConfig& host,
                                             const CalibrationRecord& record);

}  // namespace host
}  // namespace omni
