/// @file omni_driver.hpp
/// @brief omni_driver: the ROS 1 edge of the robot. It opens the backend
///        (omni_host::openBackend), runs the one drive loop
///        (omni_host::DriveSupervisor: calibration, velocity with its ramped
///        timeout stop, routes, e-stop) and converts between ROS messages
///        and omni structs; all estimation, limiting, kinematics and drive
///        rules live in omni_host / omni_core.
///
/// Threads: the sample loop runs in run() (the caller's thread); callbacks
/// (cmd_vel, goals, services) run on one AsyncSpinner thread. One mutex
/// guards the supervisor. The loop waits for each sample *outside* that
/// mutex, so a cmd_vel callback waits at most for one supervisor step
/// before its set points reach the backend. The simulator is not
/// thread-safe and unpaced here: the driver wraps it in a locking RobotIO
/// and paces the loop itself on a fixed grid of sample periods.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <omni_robot/SetPose.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omni_core/waypoint_follower.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/drive_supervisor.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"
#include "omni_ros/conversions.hpp"
#include "omni_ros/driver_params.hpp"

namespace omni {
namespace ros_driver {

class OmniDriver {
 public:
  static constexpr int kMaxWaypoints = host::DriveSupervisor::kMaxWaypoints;
  using Clock = std::chrono::steady_clock;

  /// Reads and validates the parameters, opens the backend, advertises.
  /// Throws ParameterError (bad parameter) or std::runtime_error (config
  /// files, backend).
  OmniDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~OmniDriver();
  OmniDriver(const OmniDriver&) = delete;
  OmniDriver& operator=(const OmniDriver&) = delete;

  /// The sample loop; returns when ROS shuts down.
  void run();

  const DriverParams& params() const { return params_; }

 private:
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onPath(const nav_msgs::Path::ConstPtr& msg);
  bool onResetOdometry(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  bool onEmergencyStop(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  bool onSetPose(omni_robot::SetPose::Request& req, omni_robot::SetPose::Response& res);
  /// dynamic_reconfigure's ~set_parameters (reconfigure.hpp: why not the stock server).
  bool onReconfigure(dynamic_reconfigure::Reconfigure::Request& req,
                     dynamic_reconfigure::Reconfigure::Response& res);

  // With mutex_ held:
  void startRouteLocked(const std::vector<Waypoint>& waypoints, const char* what);
  /// Odometry restarts at `pose` (odom frame); the loop re-anchors world -> odom.
  void setPoseLocked(const Pose2& pose, const char* why);
  /// Applies run-time parameters to the supervisor (limits, timeout, watchdog deceleration).
  void applyRuntimeLocked(const RuntimeParams& r);
  /// Logs the events of one supervisor step (calibration, watchdog, route end).
  void logEventsLocked(const host::DriveStep& step);
  void publishSetpoints(const std::array<double, kNumWheels>& wheels);

  void publish(const host::BaseState& state, const ros::Time& stamp);
  void diagLink(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagLoop(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagCommand(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagImu(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagMotors(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void publishWorldToOdom(const Pose2& world_pose_of_odom);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  DriverParams params_;
  host::HostConfig config_;
  host::Backend backend_;           // io (and sim view: ground truth, placing, arena)
  std::unique_ptr<RobotIO> io_;     // what the supervisor drives (the simulator behind a lock)
  bool pace_on_wall_grid_ = false;  // the backend does not pace itself (the unpaced simulator)
  std::unique_ptr<host::DriveSupervisor> sup_;
  double period_s_ = 0.01;
  Clock::time_point epoch_{};  // the supervisor's clock: seconds since epoch_

  // Guarded by mutex_.
  std::mutex mutex_;
  RuntimeParams runtime_{};    // dynamic_reconfigure's values
  bool runtime_dirty_ = true;  // the loop copies runtime_ into published_
  std::uint64_t service_calls_ = 0;
  bool watchdog_tripped_ = false;  // since the last accepted cmd_vel (diagnostics)
  std::uint64_t rejected_commands_ = 0;
  bool markers_dirty_ = false;
  bool odom_reset_pending_ = false;
  LinkStatus link_{};

  // Loop-thread only.
  std::uint64_t diag_samples_ = 0;
  Clock::time_point diag_since_{};
  double max_loop_s_ = 0.0;
  double diag_max_loop_s_ = 0.0;
  double diag_rate_hz_ = 0.0;
  RuntimeParams published_{};               // covariances and publish_tf the publishers use
  std::array<double, 3> gyro_sum_rad_s_{};  // gyro sum over the standstill calibration
  std::uint64_t gyro_samples_ = 0;
  std::array<double, 3> gyro_bias_rad_s_{};  // per-axis bias subtracted in imu/data
  bool gyro_bias_known_ = false;
  host::BaseState last_state_{};  // for the IMU and motor diagnostics

  // ROS interfaces
  ros::Subscriber cmd_vel_sub_, goal_sub_, path_sub_, initialpose_sub_;
  ros::Publisher odom_pub_, imu_pub_, imu_raw_pub_, mag_pub_, joint_pub_, ground_truth_pub_,
      clock_pub_;
  ros::Publisher markers_pub_, arena_pub_, setpoints_pub_;
  ros::Publisher reconfigure_descriptions_pub_, reconfigure_updates_pub_;
  ros::ServiceServer reset_srv_, estop_srv_, set_pose_srv_, reconfigure_srv_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;
  diagnostic_updater::Updater updater_;

  // Preallocated messages (reused every sample).
  boost::array<double, 36> pose_cov_{}, twist_cov_{};
  ImuNoise imu_noise_{};
  nav_msgs::Odometry odom_msg_, truth_msg_;
  geometry_msgs::TransformStamped tf_msg_;
  sensor_msgs::Imu imu_msg_, imu_raw_msg_;
  sensor_msgs::MagneticField mag_msg_;
  sensor_msgs::JointState joint_msg_;
  sensor_msgs::JointState setpoint_msg_;
};

}  // namespace ros_driver
}  // namespace omni
