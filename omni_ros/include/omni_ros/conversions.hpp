/// @file conversions.hpp
/// @brief Pure conversions between ROS messages and the omni_core / omni_host
///        structs, used by omni_driver at its edge. No node handles, no
///        clocks, no I/O: unit-tested without a ROS master (test/ros).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include "omni_core/se2.hpp"
#include "omni_core/waypoint_follower.hpp"
#include "omni_host/base_controller.hpp"

namespace omni {
namespace ros_driver {

/// Joint names in joint_states (and in urdf/omni_robot.urdf): the four
/// drive wheels in the paper's order (1 front-right, 2 rear-right,
/// 3 rear-left, 4 front-left), then the three follower encoders.
const std::array<std::string, kNumWheels + kNumFollowers>& jointNames();

/// geometry_msgs/Twist -> body twist. Returns false (out untouched) if any of
/// the six fields is non-finite. Only linear.x, linear.y and angular.z are used.
bool toTwist2(const geometry_msgs::Twist& msg, Twist2& out);

/// Planar heading -> quaternion (rotation about z).
geometry_msgs::Quaternion yawToQuaternion(double yaw_rad);
/// Roll, pitch, yaw (ZYX, REP-103) -> quaternion.
geometry_msgs::Quaternion rpyToQuaternion(double roll_rad, double pitch_rad, double yaw_rad);
/// Quaternion -> yaw of its z-axis rotation. Returns false if it is
/// non-finite or (near) zero length.
bool quaternionToYaw(const geometry_msgs::Quaternion& q, double& yaw_rad);

/// 6-element diagonal -> row-major 6x6 covariance.
boost::array<double, 36> diagonalCovariance(const std::array<double, 6>& diagonal);

/// Fills an Odometry message (pose in frame_id, twist in child_frame_id =
/// body axes) from a pose and body twist. header.stamp is left to the caller.
void fillOdometry(const Pose2& pose, const Twist2& body_twist, const std::string& frame_id,
                  const std::string& child_frame_id, const boost::array<double, 36>& pose_covariance,
                  const boost::array<double, 36>& twist_covariance, nav_msgs::Odometry& msg);

/// parent -> child transform of a planar pose (z = 0).
void fillTransform(const Pose2& pose, const std::string& parent, const std::string& child,
                   geometry_msgs::TransformStamped& msg);

/// Standard deviations used for the IMU message covariances.
struct ImuNoise {
  double orientation_rad = 0.01;
  double angular_velocity_rad_s = 1.75e-3;
  double linear_acceleration_m_s2 = 2.94e-2;
  double magnetic_field_t = 6.0e-7;
};

/// sensor_msgs/Imu (REP-145: raw rates and specific force in the IMU axes,
/// +9.81 m/s^2 on z at rest). Orientation: roll and pitch from the
/// accelerometer, yaw from the odometry heading (relative to the odom frame).
void fillImu(const host::BaseState& state, const std::string& frame_id, const ImuNoise& noise,
             sensor_msgs::Imu& msg);
void fillMagneticField(const host::BaseState& state, const std::string& frame_id, const ImuNoise& noise,
                       sensor_msgs::MagneticField& msg);

/// A JointState with jointNames() and sized arrays (position, velocity; no effort).
sensor_msgs::JointState makeJointState();
/// Wheel angles and measured speeds, follower angles and their speeds (the
/// angle change since the previous call over dt_s; 0 when dt_s <= 0).
void updateJointState(const host::BaseState& state, double dt_s, sensor_msgs::JointState& msg);

/// nav_msgs/Path -> waypoints in `odom_frame`. Every pose (and the path
/// header) must be in `odom_frame` or have an empty frame id. A pose whose
/// quaternion is all zeros has no heading (keep the current one). Returns
/// false with `error` set on a bad path (wrong frame, non-finite, too many).
bool pathToWaypoints(const nav_msgs::Path& path, const std::string& odom_frame, int max_waypoints,
                     std::vector<Waypoint>& out, std::string& error);
/// A goal (rviz "2D Nav Goal") -> one waypoint with heading.
bool goalToWaypoint(const geometry_msgs::PoseStamped& goal, const std::string& odom_frame,
                    Waypoint& out, std::string& error);

/// Markers of the active route: a line through the waypoints (from `start`)
/// and a sphere per waypoint; an empty list gives a DELETEALL.
visualization_msgs::MarkerArray waypointMarkers(const Pose2& start, const std::vector<Waypoint>& wps,
                                                const std::string& frame_id);
/// The arena's inner outline, a closed line in `frame_id` (world).
visualization_msgs::Marker arenaMarker(double hx, double hy, const std::string& frame_id);

}  // namespace ros_driver
}  // namespace omni
