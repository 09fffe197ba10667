/// @file plant.hpp
/// @brief The robot's hardware without its microcontroller: the Bullet world
///        (chassis, four omni wheels, floor and walls), the four DC motors
///        driven by voltages, the motor and follower encoders and the IMU
///        (docs/simulator.md). The wheel loops are not here: they are the
///        firmware's (firmware/core), which omni::sim::Sitl runs on top.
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
  double sim_time_s = 0.0;  ///< simulation clock [s]
  Pose2 pose{};             ///< base_link in the world frame (arena centre, z up)
  Twist2 twist_world{};     ///< vx, vy in world axes [m/s], wz [rad/s]
  Twist2 twist_body{};      ///< vx, vy in base_link axes [m/s], wz [rad/s]
  std::array<double, kNumWheels>
      wheel_speed_rad_s{};  ///< true wheel speeds relative to the chassis [rad/s]
  std::array<double, kNumWheels> wheel_angle_rad{};  ///< true accumulated wheel angles [rad]
  std::array<double, kNumFollowers>
      follower_travel_m{};  ///< true contact travel along each follower's rolling direction [m]
  std::array<double, kNumWheels> motor_current_a{};  ///< winding currents [A]
  std::array<double, kNumWheels> motor_voltage_v{};  ///< applied driver voltages [V]
  double chassis_z_m = 0.0;                          ///< chassis origin height above the floor [m]
};

/// One follower as built (evaluation only): the drawn mount and diameter errors applied.
struct FollowerTruth {
  std::array<double, 2> position_m{};         ///< true contact point in base_link [m]
  std::array<double, 2> rolling_direction{};  ///< true unit rolling direction
  double diameter_m = 0.0;                    ///< true wheel diameter [m]
  double slip_mean_rel = 0.0;                 ///< mean fraction of travel lost to slip
  /// The diameter the counts imply: diameter_m / (1 - slip_mean_rel) [m].
  double effectiveDiameterM() const { return diameter_m / (1.0 - slip_mean_rel); }
};

/// The sensors' systematic terms as drawn for this seed (evaluation only:
/// to judge a calibration against the truth). Matrices row-major.
struct SensorTruth {
  std::array<FollowerTruth, kNumFollowers> followers{};
  /// gyro = M w + nonlinearity(w) + bias + noise (docs/simulator.md)
  std::array<double, 9> gyro_matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> gyro_nonlinearity_rel_fs{};  ///< per axis, fraction of full scale
  double gyro_full_scale_rad_s = 0.0;                ///< range the nonlinearity refers to [rad/s]
  std::array<double, 3> gyro_bias_initial_rad_s{};   ///< at t = 0 (then a random walk) [rad/s]
  /// accel = M f + bias + noise
  std::array<double, 9> accel_matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> accel_bias_m_s2{};
  std::array<double, 3> mag_hard_iron_t{};                         ///< [T]
  std::array<double, 9> mag_soft_iron{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< applied before the offset
  std::array<double, 3> magnetic_field_world_t{};                  ///< [T]
  double gravity_m_s2 = 0.0;                                       ///< [m/s^2]
};

/// The gyro's full scale as the firmware configures it (MPU-9250 FS_SEL = 0,
/// firmware/drivers/src/mpu9250.cpp; omni_protocol kGyroLsbRadS = 1/131 deg/s).
double gyroFullScaleRadS();

/// The systematic terms seed `seed` draws for `cfg`'s robot under its
/// noise profile (docs/simulator.md): the IMU's sensitivity matrices,
/// nonlinearity and initial biases, the followers' true diameters, contact
/// points and rolling directions, and (not drawn, from the profile) the
/// magnetometer's iron and the followers' mean slip. A random stream of its
/// own: the run's noise (white noise, bias random walk, slip noise) does not
/// depend on it. What `omni plant` writes; a Plant builds config.drawn if
/// set, these otherwise.
config::DrawnSpec drawSystematicTerms(const SimConfig& cfg, std::uint64_t seed);

/// Arena extent, world frame: x in [-half_x, half_x], y in [-half_y, half_y]
/// (inner faces of the walls).
struct ArenaBounds {
  double half_x_m = 1.2;
  double half_y_m = 1.2;
};

/// Bullet rigid-body world at simulation.physics_rate_hz, DC motor models,
/// quantized motor and follower encoders, 9-DoF IMU with the configured
/// noise. Every random source is derived from the one seed: the robot's
/// systematic terms too, unless config.drawn gives them. Not thread-safe.
class Plant {
 public:
  /// Builds the world with the robot at the arena centre, at rest, yaw 0.
  /// Throws std::runtime_error on an invalid config (validateSimConfig).
  Plant(const SimConfig& config, std::uint64_t seed);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Advances one physics step with these H-bridge output voltages [V]
  /// (clamped to motor.voltage_limit_v by the motor model), paper wheel order.
  void step(const std::array<double, kNumWheels>& voltage_v);
  /// Quadrature counts since start (not wrapped: the board's counter
  /// registers hold the low bits).
  std::int64_t motorCount(int wheel) const;
  std::int64_t followerCount(int follower) const;
  /// The IMU's reading of its last output period; returns true once per new
  /// reading (at imu.rate_hz), false in between.
  bool takeImu(ImuReading& out);

  /// Places the robot at `world_pose`, at rest; clears the motor states.
  /// Encoder counters keep counting (as hardware does).
  void resetPose(const Pose2& world_pose);
  GroundTruth truth() const;
  /// The sensors' drawn systematic terms. Evaluation code only.
  const SensorTruth& sensorTruth() const;
  ArenaBounds arena() const;
  std::uint64_t steps() const;  ///< physics steps since construction
  double stepS() const;         ///< physics step [s]
  const SimConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
}  // namespace omni
