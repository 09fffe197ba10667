/// @file calibration_routine.hpp
/// @brief The calibration routine of `omni calibrate` (docs/calibration.md):
///        the legs it drives, how each ends at a measured pose, and the
///        UMBmark measure E_max,syst of Borenstein and Feng (1996). The drive
///        loop is the DriveSupervisor every front end uses; where the robot
///        really stopped comes from a caller-supplied measurement (simulator
///        ground truth, a person with a tape measure, or a file). No ROS.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "omni_core/angles.hpp"
#include "omni_core/se2.hpp"
#include "omni_core/waypoint_follower.hpp"
#include "omni_calibration/calibration_fit.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"

namespace omni {
namespace host {

/// Borenstein's square direction, for the UMBmark legs.
enum class SquareDirection { kNone, kClockwise, kCounterClockwise };

/// One leg: a route (closed loop on the odometry) or an open-loop spin in
/// place, then a standstill hold, then a measured pose.
struct CalibrationLeg {
  std::string name;                 ///< short, for prompts and reports
  std::string purpose;              ///< what it makes observable
  bool spin = false;                ///< true: turn in place by spin_angle_rad at spin_rate_rad_s
  double spin_angle_rad = 0.0;      ///< signed, CCW +
  double spin_rate_rad_s = 1.0;     ///< > 0
  std::vector<Waypoint> waypoints;  ///< route legs, start frame
  MotionMode mode = MotionMode::kTrajectory;
  SquareDirection square = SquareDirection::kNone;
  double hold_s = 1.0;         ///< standstill before the measurement [s]
  double max_speed_m_s = 0.0;  ///< route cruise speed [m/s]; 0 = control.yaml's route.max_speed_m_s
};

/// Routine geometry. The legs stay within [0, side_m]^2 of the start frame
/// (plus the chassis footprint), so side 1.0 m fits the 2.4 m arena.
struct RoutineConfig {
  double side_m = 1.0;  ///< straight runs and squares [m], (0.2, 5]
  /// Each spin [rad]: half a turn, where a lever-arm error moves the
  /// believed centre farthest (2 |error|; a whole turn brings it back).
  double spin_angle_rad = kPi;
  /// UMBmark squares of each direction in the validation, [1, 10]
  /// (Borenstein drives 5; each pair takes about 55 s).
  int validation_runs = 1;
  int spin_repeats = 3;          ///< pairs of half turns (a CCW and a CW each), [1, 10]
  double spin_rate_rad_s = 1.0;  ///< [rad/s], slow enough for the compass (100 samples/rad)
  double hold_s = 0.8;           ///< standstill before each measurement [s]
  int straight_repeats = 3;      ///< out-and-back runs along each body axis, [1, 10]
  double run_speed_m_s = 0.5;    ///< cruise speed of the straight runs [m/s], [0.05, 1]
};

void validateRoutineConfig(const RoutineConfig& config);

/// The calibration legs: straight_repeats times out and back along body x
/// and along body y, spin_repeats half-turn spins each way, a counter-clockwise and a clockwise
/// square turning at the corners (UMBmark with robot.yaml's values).
std::vector<CalibrationLeg> calibrationLegs(const RoutineConfig& config);
/// The validation legs: validation_runs pairs of UMBmark squares.
std::vector<CalibrationLeg> validationLegs(const RoutineConfig& config);

/// What the routine asks its measurer for.
struct MeasurementRequest {
  int index = 0;                        ///< 1-based over the whole session
  int count = 0;                        ///< measurements in the session
  const CalibrationLeg* leg = nullptr;  ///< nullptr for the start
  Pose2 target{};    ///< where the leg meant to stop (the floor mark), start frame
  Pose2 estimate{};  ///< where the odometry believes it stopped
};
/// Returns where the robot really is (start frame). Index 0 (leg nullptr)
/// asks for the start, where the robot was placed: a person's answer is
/// `target` itself; a simulator's is its ground truth. May throw to abort.
using Measurer = std::function<Pose2(const MeasurementRequest&)>;
/// Returns true to abort (e.g. a signal); checked every sample.
using AbortCheck = std::function<bool()>;

/// One UMBmark run: return position error = measured - believed [m].
struct SquareRun {
  SquareDirection direction = SquareDirection::kNone;
  double error_x_m = 0.0;
  double error_y_m = 0.0;
};

/// E_max,syst: the larger of the clockwise and counter-clockwise centroid
/// distances of the return position errors [m] (Borenstein and Feng 1996).
/// Throws std::invalid_argument unless both directions have a run.
double umbmarkEmaxSyst(const std::vector<SquareRun>& runs);

struct RoutineResult {
  CalibrationRecord record;        ///< samples, measured poses, spins, standstill
  std::vector<SquareRun> squares;  ///< the square legs' return errors
  /// The drive loop's estimate at each measured pose, before its reset
  /// (aligned with record.points; the start's is the start itself).
  std::vector<Pose2> estimates;
  double duration_s = 0.0;  ///< robot time from the first sample [s]
  Pose2 final_pose{};       ///< last measured pose, start frame
  bool aborted = false;
};

/// Drives `legs` on `io` with `host`'s values: standstill calibration
/// (estimator.calibration_time_s, the accelerometer level), then each leg,
/// a hold, a measurement, and the odometry reset to the measured pose.
/// `start` is the robot's pose in the start frame when it begins (the
/// origin for the calibration, the last measured pose for the validation).
/// Throws std::runtime_error when the robot stops answering, a route is
/// refused or the gyro bias stays unknown.
RoutineResult runCalibrationLegs(const HostConfig& host, RobotIO& io,
                                 const std::vector<CalibrationLeg>& legs, const Pose2& start,
                                 int first_index, int total_count, const Measurer& measure,
                                 const AbortCheck& abort);

}  // namespace host
}  // namespace omni
