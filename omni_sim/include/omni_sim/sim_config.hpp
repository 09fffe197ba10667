/// @file sim_config.hpp
/// @brief Configuration of the Bullet simulator: robot (config/robot.yaml) and
///        noise profile (config/noise/<name>.yaml). All values SI, the unit is
///        in every field name or comment.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "omni_io/robot_io.hpp"

namespace omni {
namespace sim {

/// Loop rates and solver settings.
struct SimulationParams {
  double physics_rate_hz = 1000.0;  ///< Bullet step rate [Hz], >= 1000
  double control_rate_hz =
      1000.0;  ///< wheel PID rate [Hz]; physics_rate_hz / control_rate_hz integer
  double sample_period_s = 0.01;  ///< SensorSample period [s]; a whole number of physics steps
  int solver_iterations = 10;     ///< sequential-impulse iterations per step
  double gravity_m_s2 = 9.80665;  ///< magnitude of gravity [m/s^2]
};

/// Square-ish arena with four walls; world origin at its centre.
struct ArenaParams {
  double size_x_m = 2.4;          ///< inner length along world x [m]
  double size_y_m = 2.4;          ///< inner length along world y [m]
  double wall_height_m = 0.2;     ///< [m]
  double wall_thickness_m = 0.1;  ///< [m]
  double floor_friction = 1.0;    ///< Coulomb coefficient (product with the body's)
  double wall_friction = 0.3;     ///< Coulomb coefficient
};

/// Octagonal chassis (a rectangle with 45-degree corner cuts).
struct ChassisParams {
  double mass_kg = 8.0;  ///< [kg] > 0
  std::array<double, 3> inertia_kg_m2{0.208, 0.208,
                                      0.403};  ///< principal moments about the COM [kg m^2]
  double length_m = 0.55;                      ///< extent along body x [m]
  double width_m = 0.55;                       ///< extent along body y [m]
  double corner_cut_m = 0.161;                 ///< leg of each 45-degree corner cut [m]
  double height_m = 0.10;                      ///< [m]
  double ground_clearance_m = 0.03;            ///< floor to chassis underside [m]
  double friction = 0.3;                       ///< Coulomb coefficient of the chassis shell
};

/// The four driven omni wheels (paper's X layout, omni_core presets::paperXBase).
struct WheelParams {
  double radius_m = 0.05;    ///< [m] > 0
  double distance_m = 0.24;  ///< wheel contact to chassis centre [m] > 0
  double mass_kg = 0.3;      ///< wheel mass [kg] > 0
  double friction = 1.0;     ///< rolling-direction Coulomb coefficient
};

/// DC gear motor (PG45 class) and its driver. Quasi-static brushed DC model
/// with winding inductance, referred to the wheel through the gearbox.
struct MotorParams {
  double supply_voltage_v = 24.0;               ///< battery [V]
  double voltage_limit_v = 24.0;                ///< max |driver output| [V] (<= supply)
  double torque_constant_nm_per_a = 0.038;      ///< Kt at the motor shaft [N m/A]
  double back_emf_v_s_per_rad = 0.038;          ///< Ke at the motor shaft [V s/rad]
  double winding_resistance_ohm = 2.0;          ///< [Ohm]
  double winding_inductance_h = 0.001;          ///< [H]
  double gear_ratio = 19.2;                     ///< motor turns per wheel turn
  double gear_efficiency = 0.8;                 ///< (0, 1]
  double rotor_inertia_kg_m2 = 5e-6;            ///< at the motor shaft [kg m^2]
  double coulomb_friction_nm = 0.005;           ///< at the motor shaft [N m]
  double viscous_friction_nm_s_per_rad = 1e-5;  ///< at the motor shaft [N m s/rad]
  double current_limit_a = 10.0;                ///< driver current limit [A]
  double encoder_counts_per_wheel_rev = 38400;  ///< quadrature counts per wheel revolution
  int counter_bits = 32;                        ///< width of the raw counters, 8..32
};

/// Wheel speed loops (omni::Pid, ideal form). Output: volts.
struct WheelPidParams {
  double kp_v_per_rad_s = 3.0;             ///< [V/(rad/s)]
  double ti_s = 0.02;                      ///< integral time [s]
  double td_s = 0.003;                     ///< derivative time [s]
  double derivative_filter_tau_s = 0.002;  ///< D-term measurement filter [s]
  double speed_window_s = 0.01;  ///< encoder differencing window for the speed estimate [s]
};

/// One spring-loaded follower (dead-wheel) encoder.
struct FollowerParams {
  std::array<double, 2> position_m{0.0, 0.0};         ///< contact point in base_link [m]
  std::array<double, 2> rolling_direction{1.0, 0.0};  ///< unit vector in base_link
  double wheel_diameter_m = 0.058;                    ///< nominal diameter [m]
  double counts_per_rev = 2000;                       ///< quadrature counts per follower revolution
};

struct FollowerSetParams {
  int counter_bits = 16;  ///< width of the raw counters, 8..32
  std::array<FollowerParams, kNumFollowers> followers{};
};

/// 9-DoF IMU at the chassis centre, axes = body axes.
struct ImuParams {
  double rate_hz = 100.0;  ///< output data rate [Hz]; physics_rate_hz / rate_hz integer
  /// Earth field in world axes [T] (world x, y, z up).
  std::array<double, 3> magnetic_field_world_t{3.8e-5, 0.0, 2.3e-5};
};

/// Noise profile (config/noise/<name>.yaml). Zero everywhere = ideal.
struct NoiseParams {
  std::string name;  ///< profile name or path it came from
  // Gyro
  double gyro_noise_density_rad_s_sqrt_hz =
      0.0;  ///< white noise [rad/s/sqrt(Hz)]; sample sigma = density*sqrt(rate)
  double gyro_bias_initial_max_rad_s = 0.0;  ///< initial bias, uniform in +-max per axis [rad/s]
  double gyro_bias_random_walk_rad_s_sqrt_s = 0.0;  ///< bias random walk [rad/s/sqrt(s)]
  /// Sensitivity scale factor error, uniform in +-max per axis (diagonal of M - 1).
  double gyro_scale_error_max_rel = 0.0;
  /// Cross-axis sensitivity, each off-diagonal of M uniform in +-max.
  double gyro_cross_axis_max_rel = 0.0;
  /// Nonlinearity (best-fit straight line), per axis uniform in +-max, as a
  /// fraction of the full scale (plant.cpp: gyroNonlinearity).
  double gyro_nonlinearity_max_rel_fs = 0.0;
  // Accelerometer
  double accel_noise_density_m_s2_sqrt_hz = 0.0;  ///< [m/s^2/sqrt(Hz)]
  std::array<double, 3> accel_bias_initial_max_m_s2{0.0, 0.0,
                                                    0.0};  ///< uniform +-max per axis [m/s^2]
  double accel_scale_error_max_rel = 0.0;  ///< initial scale tolerance, uniform +-max per axis
  double accel_cross_axis_max_rel = 0.0;   ///< cross-axis sensitivity, each off-diagonal +-max
  // Magnetometer
  double mag_noise_t = 0.0;  ///< white noise per sample, per axis, 1 sigma [T]
  std::array<double, 3> mag_hard_iron_t{0.0, 0.0, 0.0};  ///< constant offset [T]
  std::array<double, 9> mag_soft_iron{1, 0, 0, 0, 1,
                                      0, 0, 0, 1};  ///< row-major 3x3, applied before the offset
  // Follower encoders
  double follower_diameter_error_rel =
      0.0;                              ///< 1 sigma relative error of the true diameter vs nominal
  double follower_slip_mean_rel = 0.0;  ///< mean fraction of travel lost to slip (under-reading)
  double follower_slip_noise_m_sqrt_m =
      0.0;  ///< random slip: sigma grows as this * sqrt(distance) [m/sqrt(m)]
  /// Mount error of the contact point, uniform in +-max per axis (body x, y), per follower [m].
  double follower_position_error_max_m = 0.0;
  /// Mount error of the rolling direction, a rotation uniform in +-max, per follower [rad].
  double follower_direction_error_max_rad = 0.0;
};

/// Everything the simulator needs.
struct SimConfig {
  std::string robot_file;  ///< path of the robot YAML it was loaded from (for messages)
  SimulationParams simulation{};
  ArenaParams arena{};
  ChassisParams chassis{};
  WheelParams wheels{};
  MotorParams motor{};
  WheelPidParams wheel_pid{};
  FollowerSetParams followers{};
  ImuParams imu{};
  NoiseParams noise{};
};

/// Loads robot.yaml and a noise profile. `noise_profile_or_path` is either a
/// profile name ("ideal", "realistic", "paper-like"), resolved to
/// config/noise/<name>.yaml next to robot.yaml, or a path to a YAML file.
/// Throws std::runtime_error naming the key, the file and (where known) the
/// line for: unreadable files, YAML syntax errors, missing keys, unknown keys,
/// wrong types and out-of-range values.
SimConfig loadSimConfig(const std::string& robot_yaml, const std::string& noise_profile_or_path);

/// The same for a plant that differs from the configured robot (`--plant`):
/// the robot is read from `plant_yaml` (same schema, same checks), a profile
/// name is resolved next to `configured_robot_yaml`, as the host's is.
SimConfig loadPlantConfig(const std::string& plant_yaml, const std::string& configured_robot_yaml,
                          const std::string& noise_profile_or_path);

/// The same for the text of both files (the names stand for the files in messages).
SimConfig parseSimConfig(const std::string& robot_text, const std::string& robot_name,
                         const std::string& noise_text, const std::string& noise_name);

/// Same validation as the loader applies, for configs built in code.
/// Throws std::runtime_error naming the key.
void validateSimConfig(const SimConfig& config);

/// Radius of the circle around base_link that holds the octagonal chassis
/// (its farthest corner), i.e. how far the robot reaches whatever its yaw [m].
double footprintRadiusM(const SimConfig& config);

}  // namespace sim
}  // namespace omni
