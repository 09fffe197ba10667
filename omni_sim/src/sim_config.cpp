/// @file sim_config.cpp
/// @brief Reads SimConfig through omni_config and validates it. Range errors
///        read "FILE:LINE:COL: key 'a.b' = VALUE: allowed RANGE".
#include "omni_sim/sim_config.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "omni_config/yaml_file.hpp"

namespace omni {
namespace sim {
namespace {

using config::ConfigError;
using config::Range;

/// Maps a dotted key to where it was read ("FILE:LINE:COL"), for messages.
using Locator = std::function<std::string(const std::string& key)>;

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& key, const std::string& what, const Locator& where) {
  throw ConfigError(where(key) + ": key '" + key + "' " + what);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(const std::string& key, double v, const Range& r, const Locator& where) {
  if (!r.contains(v) || std::isinf(v)) {
    throw ConfigError(config::rangeMessage(where(key), key, fmt(v), r.text()));
  }
}
void requirePositive(const std::string& key, double v, const Locator& where) {
  require(key, v, {0.0, Bound::kOpen, kInf, Bound::kOpen}, where);
}
void requireNonNegative(const std::string& key, double v, const Locator& where) {
  require(key, v, {0.0, Bound::kClosed, kInf, Bound::kOpen}, where);
}
void requireRange(const std::string& key, double v, double lo, double hi, const Locator& where) {
  require(key, v, config::closed(lo, hi), where);
}
void requireFinite(const std::string& key, double v, const Locator& where) {
  require(key, v, config::finite(), where);
}
/// a / b must be a whole number >= 1.
void requireRatio(const std::string& key, double a, double b, const std::string& what,
                  const Locator& where) {
  const double r = a / b;
  if (!(r >= 1.0 - 1e-9) || std::abs(r - std::round(r)) > 1e-6) {
    fail(key, "gives a ratio " + fmt(r) + " " + what + " that is not a whole number >= 1", where);
  }
}

void validate(const SimConfig& c, const Locator& w) {
  const auto& s = c.simulation;
  // Below 1 kHz the wheel contacts are not resolved (issue 3); above 100 kHz a
  // simulated second costs minutes.
  requireRange("simulation.physics_rate_hz", s.physics_rate_hz, 1000.0, 1e5, w);
  requireRange("simulation.control_rate_hz", s.control_rate_hz, 1.0, s.physics_rate_hz, w);
  requireRatio("simulation.control_rate_hz", s.physics_rate_hz, s.control_rate_hz,
               "(physics_rate_hz / control_rate_hz)", w);
  requireRange("simulation.sample_period_s", s.sample_period_s, 1e-3, 1.0, w);
  requireRatio("simulation.sample_period_s", s.sample_period_s * s.physics_rate_hz, 1.0,
               "(sample_period_s * physics_rate_hz)", w);
  requireRange("simulation.solver_iterations", s.solver_iterations, 1, 1000, w);
  requireNonNegative("simulation.gravity_m_s2", s.gravity_m_s2, w);

  const auto& a = c.arena;
  requirePositive("arena.size_x_m", a.size_x_m, w);
  requirePositive("arena.size_y_m", a.size_y_m, w);
  requirePositive("arena.wall_height_m", a.wall_height_m, w);
  requirePositive("arena.wall_thickness_m", a.wall_thickness_m, w);
  requireNonNegative("arena.floor_friction", a.floor_friction, w);
  requireNonNegative("arena.wall_friction", a.wall_friction, w);

  const auto& ch = c.chassis;
  requirePositive("chassis.mass_kg", ch.mass_kg, w);
  for (int i = 0; i < 3; ++i) {
    requirePositive("chassis.inertia_kg_m2", ch.inertia_kg_m2[i], w);
  }
  requirePositive("chassis.length_m", ch.length_m, w);
  requirePositive("chassis.width_m", ch.width_m, w);
  requireRange("chassis.corner_cut_m", ch.corner_cut_m, 0.0,
               0.5 * std::min(ch.length_m, ch.width_m) - 1e-3, w);
  requirePositive("chassis.height_m", ch.height_m, w);
  requirePositive("chassis.ground_clearance_m", ch.ground_clearance_m, w);
  requireNonNegative("chassis.friction", ch.friction, w);

  const auto& wh = c.wheels;
  requirePositive("wheels.radius_m", wh.radius_m, w);
  requirePositive("wheels.distance_m", wh.distance_m, w);
  requirePositive("wheels.mass_kg", wh.mass_kg, w);
  requirePositive("wheels.friction", wh.friction, w);
  if (!(ch.ground_clearance_m < 2.0 * wh.radius_m)) {
    fail("chassis.ground_clearance_m",
         "= " + fmt(ch.ground_clearance_m) + " must be below the wheel diameter " +
             fmt(2.0 * wh.radius_m) + " (wheels.radius_m)",
         w);
  }

  const auto& m = c.motor;
  requirePositive("motor.supply_voltage_v", m.supply_voltage_v, w);
  requireRange("motor.voltage_limit_v", m.voltage_limit_v, 1e-6, m.supply_voltage_v, w);
  requirePositive("motor.torque_constant_nm_per_a", m.torque_constant_nm_per_a, w);
  requirePositive("motor.back_emf_v_s_per_rad", m.back_emf_v_s_per_rad, w);
  requirePositive("motor.winding_resistance_ohm", m.winding_resistance_ohm, w);
  requireNonNegative("motor.winding_inductance_h", m.winding_inductance_h, w);
  requirePositive("motor.gear_ratio", m.gear_ratio, w);
  requireRange("motor.gear_efficiency", m.gear_efficiency, 1e-3, 1.0, w);
  requireNonNegative("motor.rotor_inertia_kg_m2", m.rotor_inertia_kg_m2, w);
  requireNonNegative("motor.coulomb_friction_nm", m.coulomb_friction_nm, w);
  requireNonNegative("motor.viscous_friction_nm_s_per_rad", m.viscous_friction_nm_s_per_rad, w);
  requirePositive("motor.current_limit_a", m.current_limit_a, w);
  requireRange("motor.encoder_counts_per_wheel_rev", m.encoder_counts_per_wheel_rev, 1.0, 1e9, w);
  requireRange("motor.counter_bits", m.counter_bits, 8, 32, w);

  const auto& p = c.wheel_pid;
  requirePositive("wheel_pid.kp_v_per_rad_s", p.kp_v_per_rad_s, w);
  if (!(p.ti_s > 0.0)) {
    throw ConfigError(config::rangeMessage(w("wheel_pid.ti_s"), "wheel_pid.ti_s", fmt(p.ti_s),
                                           "(0, inf] (.inf disables)"));
  }
  requireNonNegative("wheel_pid.td_s", p.td_s, w);
  requireNonNegative("wheel_pid.derivative_filter_tau_s", p.derivative_filter_tau_s, w);
  requirePositive("wheel_pid.speed_window_s", p.speed_window_s, w);
  requireRatio("wheel_pid.speed_window_s", p.speed_window_s * s.control_rate_hz, 1.0,
               "(speed_window_s * control_rate_hz)", w);

  requireRange("followers.counter_bits", c.followers.counter_bits, 8, 32, w);
  for (int k = 0; k < kNumFollowers; ++k) {
    const auto& f = c.followers.followers[k];
    const std::string pre = "followers.list[" + std::to_string(k) + "].";
    requireFinite(pre + "position_m", f.position_m[0], w);
    requireFinite(pre + "position_m", f.position_m[1], w);
    const double n = std::hypot(f.rolling_direction[0], f.rolling_direction[1]);
    if (!(std::abs(n - 1.0) < 1e-6)) {
      fail(pre + "rolling_direction", "has norm " + fmt(n) + "; it must be a unit vector", w);
    }
    requirePositive(pre + "wheel_diameter_m", f.wheel_diameter_m, w);
    requireRange(pre + "counts_per_rev", f.counts_per_rev, 1.0, 1e9, w);
  }

  requireRange("imu.rate_hz", c.imu.rate_hz, 1.0, s.physics_rate_hz, w);
  requireRatio("imu.rate_hz", s.physics_rate_hz, c.imu.rate_hz, "(physics_rate_hz / rate_hz)", w);
  for (double b : c.imu.magnetic_field_world_t) requireFinite("imu.magnetic_field_world_t", b, w);

  const auto& nz = c.noise;
  requireNonNegative("gyro.noise_density_rad_s_sqrt_hz", nz.gyro_noise_density_rad_s_sqrt_hz, w);
  requireNonNegative("gyro.bias_initial_max_rad_s", nz.gyro_bias_initial_max_rad_s, w);
  requireNonNegative("gyro.bias_random_walk_rad_s_sqrt_s", nz.gyro_bias_random_walk_rad_s_sqrt_s,
                     w);
  // Datasheet-scale terms; the bounds keep M well away from singular.
  requireRange("gyro.scale_error_max_rel", nz.gyro_scale_error_max_rel, 0.0, 0.2, w);
  requireRange("gyro.cross_axis_max_rel", nz.gyro_cross_axis_max_rel, 0.0, 0.1, w);
  requireRange("gyro.nonlinearity_max_rel_fs", nz.gyro_nonlinearity_max_rel_fs, 0.0, 0.05, w);
  requireNonNegative("accel.noise_density_m_s2_sqrt_hz", nz.accel_noise_density_m_s2_sqrt_hz, w);
  for (double b : nz.accel_bias_initial_max_m_s2)
    requireNonNegative("accel.bias_initial_max_m_s2", b, w);
  requireRange("accel.scale_error_max_rel", nz.accel_scale_error_max_rel, 0.0, 0.2, w);
  requireRange("accel.cross_axis_max_rel", nz.accel_cross_axis_max_rel, 0.0, 0.1, w);
  requireNonNegative("mag.noise_t", nz.mag_noise_t, w);
  for (double b : nz.mag_hard_iron_t) requireFinite("mag.hard_iron_t", b, w);
  for (double b : nz.mag_soft_iron) requireFinite("mag.soft_iron", b, w);
  requireRange("follower.diameter_error_rel", nz.follower_diameter_error_rel, 0.0, 0.1, w);
  requireRange("follower.slip_mean_rel", nz.follower_slip_mean_rel, 0.0, 0.5, w);
  requireNonNegative("follower.slip_noise_m_sqrt_m", nz.follower_slip_noise_m_sqrt_m, w);
  // A centimetre or 10 degrees is a broken mount, not a tolerance.
  requireRange("follower.position_error_max_m", nz.follower_position_error_max_m, 0.0, 0.01, w);
  requireRange("follower.direction_error_max_rad", nz.follower_direction_error_max_rad, 0.0, 0.175,
               w);
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

void readRobot(config::Section& root, SimConfig& c) {
  {
    config::Section r = root.section("simulation");
    c.simulation.physics_rate_hz = r.number("physics_rate_hz");
    c.simulation.control_rate_hz = r.number("control_rate_hz");
    c.simulation.sample_period_s = r.number("sample_period_s");
    c.simulation.solver_iterations = r.integer("solver_iterations", INT_MIN, INT_MAX);
    c.simulation.gravity_m_s2 = r.number("gravity_m_s2");
    r.finish();
  }
  {
    config::Section r = root.section("arena");
    c.arena.size_x_m = r.number("size_x_m");
    c.arena.size_y_m = r.number("size_y_m");
    c.arena.wall_height_m = r.number("wall_height_m");
    c.arena.wall_thickness_m = r.number("wall_thickness_m");
    c.arena.floor_friction = r.number("floor_friction");
    c.arena.wall_friction = r.number("wall_friction");
    r.finish();
  }
  {
    config::Section r = root.section("chassis");
    c.chassis.mass_kg = r.number("mass_kg");
    c.chassis.inertia_kg_m2 = r.numbers<3>("inertia_kg_m2");
    c.chassis.length_m = r.number("length_m");
    c.chassis.width_m = r.number("width_m");
    c.chassis.corner_cut_m = r.number("corner_cut_m");
    c.chassis.height_m = r.number("height_m");
    c.chassis.ground_clearance_m = r.number("ground_clearance_m");
    c.chassis.friction = r.number("friction");
    r.finish();
  }
  {
    config::Section r = root.section("wheels");
    c.wheels.radius_m = r.number("radius_m");
    c.wheels.distance_m = r.number("distance_m");
    c.wheels.mass_kg = r.number("mass_kg");
    c.wheels.friction = r.number("friction");
    r.finish();
  }
  {
    config::Section r = root.section("motor");
    auto& m = c.motor;
    m.supply_voltage_v = r.number("supply_voltage_v");
    m.voltage_limit_v = r.number("voltage_limit_v");
    m.torque_constant_nm_per_a = r.number("torque_constant_nm_per_a");
    m.back_emf_v_s_per_rad = r.number("back_emf_v_s_per_rad");
    m.winding_resistance_ohm = r.number("winding_resistance_ohm");
    m.winding_inductance_h = r.number("winding_inductance_h");
    m.gear_ratio = r.number("gear_ratio");
    m.gear_efficiency = r.number("gear_efficiency");
    m.rotor_inertia_kg_m2 = r.number("rotor_inertia_kg_m2");
    m.coulomb_friction_nm = r.number("coulomb_friction_nm");
    m.viscous_friction_nm_s_per_rad = r.number("viscous_friction_nm_s_per_rad");
    m.current_limit_a = r.number("current_limit_a");
    m.encoder_counts_per_wheel_rev = r.number("encoder_counts_per_wheel_rev");
    m.counter_bits = r.integer("counter_bits", INT_MIN, INT_MAX);
    r.finish();
  }
  {
    config::Section r = root.section("wheel_pid");
    auto& p = c.wheel_pid;
    p.kp_v_per_rad_s = r.number("kp_v_per_rad_s");
    p.ti_s = r.number("ti_s");
    p.td_s = r.number("td_s");
    p.derivative_filter_tau_s = r.number("derivative_filter_tau_s");
    p.speed_window_s = r.number("speed_window_s");
    r.finish();
  }
  {
    config::Section r = root.section("followers");
    c.followers.counter_bits = r.integer("counter_bits", INT_MIN, INT_MAX);
    std::vector<config::Section> list = r.list("list", kNumFollowers, kNumFollowers);
    for (int k = 0; k < kNumFollowers; ++k) {
      config::Section& f = list[static_cast<std::size_t>(k)];
      auto& fp = c.followers.followers[k];
      fp.position_m = f.numbers<2>("position_m");
      fp.rolling_direction = f.numbers<2>("rolling_direction");
      fp.wheel_diameter_m = f.number("wheel_diameter_m");
      fp.counts_per_rev = f.number("counts_per_rev");
      f.finish();
    }
    r.finish();
  }
  {
    config::Section r = root.section("imu");
    c.imu.rate_hz = r.number("rate_hz");
    c.imu.magnetic_field_world_t = r.numbers<3>("magnetic_field_world_t");
    r.finish();
  }
  root.finish();
}

void readNoise(config::Section& root, NoiseParams& n) {
  {
    config::Section r = root.section("gyro");
    n.gyro_noise_density_rad_s_sqrt_hz = r.number("noise_density_rad_s_sqrt_hz");
    n.gyro_bias_initial_max_rad_s = r.number("bias_initial_max_rad_s");
    n.gyro_bias_random_walk_rad_s_sqrt_s = r.number("bias_random_walk_rad_s_sqrt_s");
    n.gyro_scale_error_max_rel = r.number("scale_error_max_rel");
    n.gyro_cross_axis_max_rel = r.number("cross_axis_max_rel");
    n.gyro_nonlinearity_max_rel_fs = r.number("nonlinearity_max_rel_fs");
    r.finish();
  }
  {
    config::Section r = root.section("accel");
    n.accel_noise_density_m_s2_sqrt_hz = r.number("noise_density_m_s2_sqrt_hz");
    n.accel_bias_initial_max_m_s2 = r.numbers<3>("bias_initial_max_m_s2");
    n.accel_scale_error_max_rel = r.number("scale_error_max_rel");
    n.accel_cross_axis_max_rel = r.number("cross_axis_max_rel");
    r.finish();
  }
  {
    config::Section r = root.section("mag");
    n.mag_noise_t = r.number("noise_t");
    n.mag_hard_iron_t = r.numbers<3>("hard_iron_t");
    n.mag_soft_iron = r.numbers<9>("soft_iron");
    r.finish();
  }
  {
    config::Section r = root.section("follower");
    n.follower_diameter_error_rel = r.number("diameter_error_rel");
    n.follower_slip_mean_rel = r.number("slip_mean_rel");
    n.follower_slip_noise_m_sqrt_m = r.number("slip_noise_m_sqrt_m");
    n.follower_position_error_max_m = r.number("position_error_max_m");
    n.follower_direction_error_max_rad = r.number("direction_error_max_rad");
    r.finish();
  }
  root.finish();
}

/// Validation of a config read from files: errors point at the key's value.
void validateRead(const SimConfig& c, const config::Section& robot, const config::Section& noise) {
  validate(c, [&](const std::string& key) {
    const bool noise_key = key.rfind("gyro.", 0) == 0 || key.rfind("accel.", 0) == 0 ||
                           key.rfind("mag.", 0) == 0 || key.rfind("follower.", 0) == 0;
    return noise_key ? noise.marks().where(key) : robot.marks().where(key);
  });
}

}  // namespace

SimConfig parseSimConfig(const std::string& robot_text, const std::string& robot_name,
                         const std::string& noise_text, const std::string& noise_name) {
  SimConfig c;
  c.robot_file = robot_name;
  config::Section robot = config::Section::parse(robot_text, robot_name);
  readRobot(robot, c);
  config::Section noise = config::Section::parse(noise_text, noise_name);
  readNoise(noise, c.noise);
  c.noise.name = noise_name;
  validateRead(c, robot, noise);
  return c;
}

void validateSimConfig(const SimConfig& config) {
  validate(config, [&](const std::string&) {
    return config.robot_file.empty() ? std::string("(config built in code)")
                                     : "(config from " + config.robot_file + ")";
  });
}

SimConfig loadSimConfig(const std::string& robot_yaml, const std::string& noise_profile_or_path) {
  return loadPlantConfig(robot_yaml, robot_yaml, noise_profile_or_path);
}

SimConfig loadPlantConfig(const std::string& plant_yaml, const std::string& configured_robot_yaml,
                          const std::string& noise_profile_or_path) {
  SimConfig c;
  c.robot_file = plant_yaml;

  config::Section robot = config::Section::load(plant_yaml);
  readRobot(robot, c);

  // Resolve the noise profile: a bare name maps to config/noise/<name>.yaml.
  const bool is_path =
      noise_profile_or_path.find('/') != std::string::npos ||
      (noise_profile_or_path.size() > 5 &&
       noise_profile_or_path.compare(noise_profile_or_path.size() - 5, 5, ".yaml") == 0);
  std::string noise_file = noise_profile_or_path;
  if (!is_path) {
    noise_file = directoryOf(configured_robot_yaml) + "/noise/" + noise_profile_or_path + ".yaml";
    if (!std::ifstream(noise_file)) {
      throw ConfigError("unknown noise profile '" + noise_profile_or_path + "' (no file " +
                        noise_file +
                        "; profiles: ideal, realistic, paper-like, or a path to a YAML file)");
    }
  }

  config::Section noise = config::Section::load(noise_file);
  readNoise(noise, c.noise);
  c.noise.name = noise_profile_or_path;
  validateRead(c, robot, noise);
  return c;
}

double footprintRadiusM(const SimConfig& c) {
  const double hx = 0.5 * c.chassis.length_m;
  const double hy = 0.5 * c.chassis.width_m;
  const double cut = c.chassis.corner_cut_m;
  return std::max(std::hypot(hx, hy - cut), std::hypot(hx - cut, hy));
}

}  // namespace sim
}  // namespace omni
