/// @file sim_robot.hpp
/// @brief The Bullet simulation of the four-wheel omni robot behind the
///        omni::RobotIO interface (docs/simulator.md).
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "omni_core/se2.hpp"
#include "omni_io/robot_io.hpp"
#include "omni_sim/sim_config.hpp"

namespace omni {
namespace sim {

/// The simulator's truth. ONLY evaluation code (tests, benchmarks, accuracy
/// reports) may read it; estimators and controllers must use SensorSample.
struct GroundTruth {
  double sim_time_s = 0.0;                  ///< simulation clock [s]
  Pose2 pose{};                             ///< base_link in the world frame (arena centre, z up)
  Twist2 twist_world{};                     ///< vx, vy in world axes [m/s], wz [rad/s]
  Twist2 twist_body{};                      ///< vx, vy in base_link axes [m/s], wz [rad/s]
  std::array<double, kNumWheels> wheel_speed_rad_s{};  ///< true wheel speeds relative to the chassis [rad/s]
  std::array<double, kNumWheels> wheel_angle_rad{};    ///< true accumulated wheel angles [rad]
  std::array<double, kNumFollowers> follower_travel_m{};  ///< true contact travel along each follower's rolling direction [m]
  std::array<double, kNumWheels> motor_current_a{};    ///< winding currents [A]
  std::array<double, kNumWheels> motor_voltage_v{};    ///< applied driver voltages [V]
  double chassis_z_m = 0.0;                 ///< chassis origin height above the floor [m]
};

/// Arena extent, world frame: x in [-half_x, half_x], y in [-half_y, half_y]
/// (inner faces of the walls).
struct ArenaBounds {
  double half_x_m = 1.2;
  double half_y_m = 1.2;
};

/// Simulated robot: Bullet rigid-body world at simulation.physics_rate_hz,
/// four wheel PID loops (omni::Pid) at control_rate_hz, DC motor models,
/// quantized motor and follower encoders, 9-DoF IMU with the configured noise.
/// Every random source is derived from the one seed. Not thread-safe.
class SimRobot : public RobotIO {
 public:
  /// Builds the world with the robot at the arena centre, at rest, yaw 0.
  /// Throws std::runtime_error on an invalid config (validateSimConfig).
  SimRobot(const SimConfig& config, std::uint64_t seed);
  ~SimRobot() override;
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  // RobotIO
  const RobotInfo& info() const override;
  /// Set points [rad/s], paper wheel order. Any non-finite value stops all
  /// wheels (set points 0) and is reported in status().message.
  void setWheelSpeeds(const std::array<double, kNumWheels>& setpoints_rad_s) override;
  /// Advances the physics by one sample period and returns the sample. With
  /// pacing off it never blocks; with pacing on it sleeps until the wall clock
  /// catches up with the simulation clock (returns false if that would exceed
  /// timeout_s).
  bool waitForSample(SensorSample& out, double timeout_s) override;
  LinkStatus status() const override;

  /// true: waitForSample paced to the wall clock (ROS driver); false (default):
  /// as fast as the CPU allows (CLI, tests).
  void setPacing(bool realtime);
  /// Places the robot at `world_pose`, at rest; clears the PID and motor
  /// states and the set points. Encoder counters keep counting (as hardware does).
  void resetPose(const Pose2& world_pose);
  /// Ground truth. Evaluation code only (see GroundTruth).
  GroundTruth groundTruth() const;
  /// Inner extent of the arena (for placing a route).
  ArenaBounds arena() const;
  /// Advances exactly one physics step (for benchmarks; no sample produced).
  void stepPhysics();
  const SimConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
}  // namespace omni
