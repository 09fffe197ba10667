/// @file omni_driver.hpp
/// @brief omni_driver: the ROS 1 edge of the robot. It opens the backend
///        (omni_host::openBackend), runs omni_host::BaseController on every
///        sample and converts between ROS messages and omni structs; all
///        estimation, limiting and kinematics live in omni_host / omni_core.
///
/// Threads: the sample loop runs in run() (the caller's thread); callbacks
/// (cmd_vel, goals, services) run on one AsyncSpinner thread. One mutex
/// guards the backend and the controller. The loop sleeps *outside* the
/// mutex until ~sample_wait_margin before the next sample is due, so a
/// cmd_vel callback waits at most that margin plus one simulation step
/// before its set points reach the backend.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/MagneticField.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "omni_core/waypoint_follower.hpp"
#include "omni_host/base_controller.hpp"
#include "omni_host/host_config.hpp"
#include "omni_io/robot_io.hpp"
#include "omni_ros/conversions.hpp"
#include "omni_ros/driver_params.hpp"

namespace omni {
namespace sim {
class SimRobot;
}
namespace ros_driver {

class OmniDriver {
 public:
  static constexpr int kMaxWaypoints = 64;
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
  enum class Mode { kIdle, kVelocity, kRoute };

  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onPath(const nav_msgs::Path::ConstPtr& msg);
  bool onResetOdometry(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  bool onEmergencyStop(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);

  // With mutex_ held:
  void startRouteLocked(const std::vector<Waypoint>& wps, const char* what);
  void cancelRouteLocked(const char* why);
  /// Sends the set points for the current mode (limiter over the time since
  /// the last send).
  void controlLocked(Clock::time_point now);
  void sendLocked(const std::array<double, kNumWheels>& wheels, Clock::time_point now);
  bool calibratingLocked() const;

  void publish(const host::BaseState& state, const ros::Time& stamp);
  void diagLink(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagLoop(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagCommand(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void publishWorldToOdom(const Pose2& world_pose_of_odom);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  DriverParams params_;
  host::HostConfig config_;
  std::unique_ptr<RobotIO> io_;
  sim::SimRobot* sim_ = nullptr;  // non-null with the sim backend (ground truth only)
  std::unique_ptr<host::BaseController> controller_;
  std::unique_ptr<WaypointFollower<kMaxWaypoints>> follower_;
  double period_s_ = 0.01;

  // Guarded by mutex_.
  std::mutex mutex_;
  Mode mode_ = Mode::kIdle;
  Twist2 target_{};
  Clock::time_point last_cmd_{};
  Clock::time_point last_send_{};
  bool estop_ = false;
  bool watchdog_tripped_ = false;
  std::uint64_t watchdog_trips_ = 0;
  std::uint64_t rejected_commands_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t sample_timeouts_ = 0;
  std::vector<Waypoint> route_;
  bool markers_dirty_ = false;
  Pose2 route_start_{};
  bool odom_reset_pending_ = false;
  LinkStatus link_{};
  std::array<double, kNumWheels> last_setpoints_{};

  // Loop-thread only.
  double calibration_s_ = 0.0;
  std::uint64_t diag_samples_ = 0;
  Clock::time_point diag_since_{};
  double max_loop_s_ = 0.0;
  double diag_max_loop_s_ = 0.0;
  double diag_rate_hz_ = 0.0;

  // ROS interfaces
  ros::Subscriber cmd_vel_sub_, goal_sub_, path_sub_;
  ros::Publisher odom_pub_, imu_pub_, mag_pub_, joint_pub_, ground_truth_pub_, clock_pub_;
  ros::Publisher markers_pub_, arena_pub_, setpoints_pub_;
  ros::ServiceServer reset_srv_, estop_srv_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_;
  diagnostic_updater::Updater updater_;

  // Preallocated messages (reused every sample).
  boost::array<double, 36> pose_cov_{}, twist_cov_{};
  ImuNoise imu_noise_{};
  nav_msgs::Odometry odom_msg_, truth_msg_;
  geometry_msgs::TransformStamped tf_msg_;
  sensor_msgs::Imu imu_msg_;
  sensor_msgs::MagneticField mag_msg_;
  sensor_msgs::JointState joint_msg_;
  sensor_msgs::JointState setpoint_msg_;
};

}  // namespace ros_driver
}  // namespace omni
