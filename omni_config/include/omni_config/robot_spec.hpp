/// @file robot_spec.hpp
/// @brief The robot (config/robot.yaml) as one plain struct, and its one
///        reader. Every key is checked once, with its range, where it is read
///        (robot_spec.cpp), including what the firmware derives from it (whole
///        microseconds per control tick, whole ticks per sample, counter
///        widths, the set-point limit): a bad robot.yaml is always a
///        ConfigError "FILE:LINE:COL: key 'a.b' = VALUE: allowed RANGE".
///        The simulator's plant and the host's geometry are mapped from it.
///        All values SI, the unit in every field name or comment.
#pragma once

#include <array>
#include <string>

#include "omni_core/follower_odometry.hpp"
#include "omni_io/robot_io.hpp"

namespace omni {
namespace config {

/// Loop rates and solver settings (robot.yaml simulation.*).
struct SimulationSpec {
  double physics_rate_hz = 1000.0;  ///< Bullet step rate [Hz], >= 1000
  double control_rate_hz =
      1000.0;  ///< wheel PID rate = firmware tick rate [Hz]; divides physics_rate_hz
  double sample_period_s = 0.01;  ///< SensorSample period [s]; a whole number of firmware ticks
  int solver_iterations = 10;     ///< sequential-impulse iterations per step
  double gravity_m_s2 = 9.80665;  ///< magnitude of gravity [m/s^2]
};

/// Square-ish arena with four walls; world origin at its centre (arena.*).
struct ArenaSpec {
  double size_x_m = 2.4;          ///< inner length along world x [m]
  double size_y_m = 2.4;          ///< inner length along world y [m]
  double wall_height_m = 0.2;     ///< [m]
  double wall_thickness_m = 0.1;  ///< [m]
  double floor_friction = 1.0;    ///< Coulomb coefficient (product with the body's)
  double wall_friction = 0.3;     ///< Coulomb coefficient
};

/// Octagonal chassis, a rectangle with 45-degree corner cuts (chassis.*).
struct ChassisSpec {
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

/// The four driven omni wheels, paper's X layout (wheels.*).
struct WheelsSpec {
  double radius_m = 0.05;    ///< [m], (0, 1]
  double distance_m = 0.24;  ///< wheel contact to chassis centre [m], (0, 10]
  double mass_kg = 0.3;      ///< wheel mass [kg] > 0
  double friction = 1.0;     ///< rolling-direction Coulomb coefficient
};

/// DC gear motor (PG45 class) and its driver (motor.*).
struct MotorSpec {
  double supply_voltage_v = 24.0;               ///< battery [V]
  double voltage_limit_v = 24.0;                ///< max |driver output| [V] (<= supply)
  double torque_constant_nm_per_a = 0.038;      ///< Kt at the motor shaft [N m/A]
  double back_emf_v_s_per_rad = 0.038;          ///< Ke at the motor shaft [V s/rad]
  double winding_resistance_ohm = 2.0;          ///< [Ohm]
  double winding_inductance_h = 0.001;          ///< [H]
  double gear_ratio = 19.2;                     ///< motor turns per wheel turn
  double gear_efficiency = 0.8;                 ///< [1e-3, 1]
  double rotor_inertia_kg_m2 = 5e-6;            ///< at the motor shaft [kg m^2]
  double coulomb_friction_nm = 0.005;           ///< at the motor shaft [N m]
  double viscous_friction_nm_s_per_rad = 1e-5;  ///< at the motor shaft [N m s/rad]
  double current_limit_a = 10.0;                ///< driver current limit [A]
  double encoder_counts_per_wheel_rev = 38400;  ///< quadrature counts per wheel revolution
  int counter_bits = 32;                        ///< width of the raw counters, 8..32
};

/// Wheel speed loops (omni::Pid, ideal form), output volts (wheel_pid.*).
struct WheelPidSpec {
  double kp_v_per_rad_s = 3.0;             ///< [V/(rad/s)]
  double ti_s = 0.02;                      ///< integral time [s], (0, inf] (.inf disables)
  double td_s = 0.003;                     ///< derivative time [s]
  double derivative_filter_tau_s = 0.002;  ///< D-term measurement filter [s]
  double speed_window_s = 0.01;  ///< encoder differencing window of the speed estimate [s]
};

/// One spring-loaded follower (dead-wheel) encoder (followers.list[i].*).
struct FollowerSpec {
  std::array<double, 2> position_m{0.0, 0.0};         ///< contact point in base_link [m]
  std::array<double, 2> rolling_direction{1.0, 0.0};  ///< unit vector in base_link
  double wheel_diameter_m = 0.058;                    ///< nominal diameter [m]
  double counts_per_rev = 2000;  ///< quadrature counts per follower revolution (all alike)
};

/// The three followers (followers.*).
struct FollowersSpec {
  int counter_bits = 16;  ///< width of the raw counters, 8..16 (the protocol carries 16)
  std::array<FollowerSpec, kNumFollowers> followers{};  ///< followers.list
};

/// 9-DoF IMU at the chassis centre, axes = body axes (imu.*).
struct ImuSpec {
  double rate_hz = 100.0;  ///< output data rate [Hz]; divides physics_rate_hz
  /// Earth field in world axes [T] (world x, y, z up).
  std::array<double, 3> magnetic_field_world_t{3.8e-5, 0.0, 2.3e-5};
};

/// The whole of robot.yaml.
struct RobotSpec {
  SimulationSpec simulation{};
  ArenaSpec arena{};
  ChassisSpec chassis{};
  WheelsSpec wheels{};
  MotorSpec motor{};
  WheelPidSpec wheel_pid{};
  FollowersSpec followers{};
  ImuSpec imu{};
};

/// The followers as omni_core's odometry takes them.
FollowerLayout followerLayout(const FollowersSpec& followers);

/// Reads and checks robot.yaml. Throws ConfigError "FILE:LINE:COL: ...".
RobotSpec readRobotSpec(const std::string& path);
/// The same for its text (`name` stands for the file in messages).
RobotSpec parseRobotSpec(const std::string& text, const std::string& name);
/// The same checks for a spec built in code; `origin` stands for the file in
/// messages ("ORIGIN: key 'a.b' = VALUE: allowed RANGE").
void checkRobotSpec(const RobotSpec& spec, const std::string& origin);

/// Relative tolerance of a ratio that must be a whole number (a rate that
/// divides another, a period of whole ticks), for values written in decimal.
inline constexpr double kWholeRatioTolerance = 1e-9;

}  // namespace config
}  // namespace omni
