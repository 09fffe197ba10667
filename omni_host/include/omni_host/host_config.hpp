/// @file host_config.hpp
/// @brief Host-side configuration: the robot geometry the host needs (from
///        config/robot.yaml) and the control parameters (config/control.yaml),
///        turned into omni_core configuration structs. No ROS.
#pragma once

#include <string>

#include "omni_core/follower_odometry.hpp"
#include "omni_core/limits.hpp"
#include "omni_core/pose_estimator.hpp"
#include "omni_core/waypoint_follower.hpp"

namespace omni {
namespace host {

struct HostConfig {
  std::string robot_file;    ///< robot.yaml it came from
  std::string control_file;  ///< control.yaml it came from

  // Geometry (robot.yaml)
  double wheel_radius_m = 0.05;              ///< wheels.radius_m
  double wheel_distance_m = 0.24;            ///< wheels.distance_m
  double motor_counts_per_wheel_rev = 38400; ///< motor.encoder_counts_per_wheel_rev
  int motor_counter_bits = 32;               ///< motor.counter_bits
  FollowerLayout followers{};                ///< followers.list
  int follower_counter_bits = 16;            ///< followers.counter_bits

  // Control (control.yaml)
  double max_wheel_speed_rad_s = 20.9;  ///< limits.max_wheel_speed_rad_s
  TwistLimits limits{};                 ///< limits.*
  PoseEstimatorConfig estimator{};      ///< estimator.* + geometry
  bool use_magnetometer = false;        ///< estimator.use_magnetometer
  double calibration_time_s = 2.0;      ///< estimator.calibration_time_s
  WaypointFollowerConfig route{};       ///< route.* + position_controller.*
};

/// Loads both files. Throws std::runtime_error naming the key, the file and
/// (where known) the line: missing files or keys, unknown keys in
/// control.yaml, wrong types, non-finite or out-of-range values.
HostConfig loadHostConfig(const std::string& robot_yaml, const std::string& control_yaml);

/// The package's config directory: $OMNI_ROBOT_CONFIG_DIR if set, else the
/// installed share/omni_robot/config, else the source tree's config/.
std::string defaultConfigDir();

}  // namespace host
}  // namespace omni
