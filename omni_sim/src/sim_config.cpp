/// @file sim_config.cpp
/// @brief YAML loader and validation for SimConfig.
#include "omni_sim/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace omni {
namespace sim {
namespace {

/// Maps a dotted key to " (file F, line L)" for messages.
using Locator = std::function<std::string(const std::string& key)>;

[[noreturn]] void fail(const std::string& key, const std::string& what, const Locator& where) {
  throw std::runtime_error("omni_sim: config key '" + key + "' " + what + where(key));
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void requirePositive(const std::string& key, double v, const Locator& where) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(key, "= " + fmt(v) + " must be finite and > 0", where);
}
void requireNonNegative(const std::string& key, double v, const Locator& where) {
  if (!(v >= 0.0) || !std::isfinite(v)) fail(key, "= " + fmt(v) + " must be finite and >= 0", where);
}
void requireRange(const std::string& key, double v, double lo, double hi, const Locator& where) {
  if (!(v >= lo && v <= hi)) {
    fail(key, "= " + fmt(v) + " must lie in [" + fmt(lo) + ", " + fmt(hi) + "]", where);
  }
}
void requireFinite(const std::string& key, double v, const Locator& where) {
  if (!std::isfinite(v)) fail(key, "= " + fmt(v) + " must be finite", where);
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
  if (!(s.physics_rate_hz >= 1000.0) || !std::isfinite(s.physics_rate_hz)) {
    fail("simulation.physics_rate_hz", "= " + fmt(s.physics_rate_hz) + " must be >= 1000", w);
  }
  requirePositive("simulation.control_rate_hz", s.control_rate_hz, w);
  requireRatio("simulation.control_rate_hz", s.physics_rate_hz, s.control_rate_hz,
               "(physics_rate_hz / control_rate_hz)", w);
  requirePositive("simulation.sample_period_s", s.sample_period_s, w);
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
    fail("chassis.ground_clearance_m", "= " + fmt(ch.ground_clearance_m) +
                                           " must be below the wheel diameter " +
                                           fmt(2.0 * wh.radius_m) + " (wheels.radius_m)", w);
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
  if (!(p.ti_s > 0.0)) fail("wheel_pid.ti_s", "= " + fmt(p.ti_s) + " must be > 0 (.inf disables)", w);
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

  requirePositive("imu.rate_hz", c.imu.rate_hz, w);
  requireRatio("imu.rate_hz", s.physics_rate_hz, c.imu.rate_hz, "(physics_rate_hz / rate_hz)", w);
  for (double b : c.imu.magnetic_field_world_t) requireFinite("imu.magnetic_field_world_t", b, w);

  const auto& nz = c.noise;
  requireNonNegative("gyro.noise_density_rad_s_sqrt_hz", nz.gyro_noise_density_rad_s_sqrt_hz, w);
  requireNonNegative("gyro.bias_initial_max_rad_s", nz.gyro_bias_initial_max_rad_s, w);
  requireNonNegative("gyro.bias_random_walk_rad_s_sqrt_s", nz.gyro_bias_random_walk_rad_s_sqrt_s, w);
  requireNonNegative("accel.noise_density_m_s2_sqrt_hz", nz.accel_noise_density_m_s2_sqrt_hz, w);
  for (double b : nz.accel_bias_initial_max_m_s2) requireNonNegative("accel.bias_initial_max_m_s2", b, w);
  requireNonNegative("mag.noise_t", nz.mag_noise_t, w);
  for (double b : nz.mag_hard_iron_t) requireFinite("mag.hard_iron_t", b, w);
  for (double b : nz.mag_soft_iron) requireFinite("mag.soft_iron", b, w);
  requireRange("follower.diameter_error_rel", nz.follower_diameter_error_rel, 0.0, 0.1, w);
  requireRange("follower.slip_mean_rel", nz.follower_slip_mean_rel, 0.0, 0.5, w);
  requireNonNegative("follower.slip_noise_m_sqrt_m", nz.follower_slip_noise_m_sqrt_m, w);
}

/// Reads one YAML mapping, remembering the line of every key and rejecting
/// keys that the loader never asked for.
class Reader {
 public:
  Reader(YAML::Node node, std::string prefix, std::string file,
         std::map<std::string, int>* lines)
      : node_(std::move(node)), prefix_(std::move(prefix)), file_(std::move(file)), lines_(lines) {
    if (!node_.IsMap()) {
      throw std::runtime_error("omni_sim: config key '" + (prefix_.empty() ? "<root>" : prefix_) +
                               "' must be a mapping" + at(node_));
    }
  }

  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    std::string s = " (file " + file_;
    if (m.line >= 0) s += ", line " + std::to_string(m.line + 1);
    return s + ")";
  }

  YAML::Node get(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) {
      const YAML::Mark m = node_.Mark();
      throw std::runtime_error("omni_sim: config key '" + full(key) + "' is missing (file " + file_ +
                               (m.line >= 0 ? ", in the mapping starting at line " +
                                                  std::to_string(m.line + 1)
                                            : std::string()) +
                               ")");
    }
    if (lines_ != nullptr) (*lines_)[full(key)] = n.Mark().line;
    return n;
  }

  double num(const std::string& key) { return toDouble(get(key), full(key)); }

  int integer(const std::string& key) {
    const YAML::Node n = get(key);
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error("omni_sim: config key '" + full(key) + "' must be an integer" + at(n));
    }
  }

  template <std::size_t N>
  std::array<double, N> vec(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsSequence() || n.size() != N) {
      throw std::runtime_error("omni_sim: config key '" + full(key) + "' must be a list of " +
                               std::to_string(N) + " numbers" + at(n));
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = toDouble(n[i], full(key));
    return out;
  }

  Reader sub(const std::string& key) { return Reader(get(key), full(key), file_, lines_); }

  /// Throws on the first key that was never read.
  void finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (used_.count(k) == 0) {
        throw std::runtime_error("omni_sim: config key '" + full(k) + "' is unknown" + at(it->first));
      }
    }
  }

  const std::string& file() const { return file_; }
  std::map<std::string, int>* lines() const { return lines_; }

 private:
  double toDouble(const YAML::Node& n, const std::string& name) const {
    if (!n.IsScalar()) {
      throw std::runtime_error("omni_sim: config key '" + name + "' must be a number" + at(n));
    }
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error("omni_sim: config key '" + name + "' must be a number, got '" +
                               n.Scalar() + "'" + at(n));
    }
  }

  YAML::Node node_;
  std::string prefix_;
  std::string file_;
  std::map<std::string, int>* lines_;
  std::set<std::string> used_;
};

YAML::Node loadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("omni_sim: cannot open " + what + " file " + path);
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error("omni_sim: YAML syntax error in " + path + ", line " +
                             std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

void readRobot(Reader& root, SimConfig& c) {
  {
    Reader r = root.sub("simulation");
    c.simulation.physics_rate_hz = r.num("physics_rate_hz");
    c.simulation.control_rate_hz = r.num("control_rate_hz");
    c.simulation.sample_period_s = r.num("sample_period_s");
    c.simulation.solver_iterations = r.integer("solver_iterations");
    c.simulation.gravity_m_s2 = r.num("gravity_m_s2");
    r.finish();
  }
  {
    Reader r = root.sub("arena");
    c.arena.size_x_m = r.num("size_x_m");
    c.arena.size_y_m = r.num("size_y_m");
    c.arena.wall_height_m = r.num("wall_height_m");
    c.arena.wall_thickness_m = r.num("wall_thickness_m");
    c.arena.floor_friction = r.num("floor_friction");
    c.arena.wall_friction = r.num("wall_friction");
    r.finish();
  }
  {
    Reader r = root.sub("chassis");
    c.chassis.mass_kg = r.num("mass_kg");
    c.chassis.inertia_kg_m2 = r.vec<3>("inertia_kg_m2");
    c.chassis.length_m = r.num("length_m");
    c.chassis.width_m = r.num("width_m");
    c.chassis.corner_cut_m = r.num("corner_cut_m");
    c.chassis.height_m = r.num("height_m");
    c.chassis.ground_clearance_m = r.num("ground_clearance_m");
    c.chassis.friction = r.num("friction");
    r.finish();
  }
  {
    Reader r = root.sub("wheels");
    c.wheels.radius_m = r.num("radius_m");
    c.wheels.distance_m = r.num("distance_m");
    c.wheels.mass_kg = r.num("mass_kg");
    c.wheels.friction = r.num("friction");
    r.finish();
  }
  {
    Reader r = root.sub("motor");
    auto& m = c.motor;
    m.supply_voltage_v = r.num("supply_voltage_v");
    m.voltage_limit_v = r.num("voltage_limit_v");
    m.torque_constant_nm_per_a = r.num("torque_constant_nm_per_a");
    m.back_emf_v_s_per_rad = r.num("back_emf_v_s_per_rad");
    m.winding_resistance_ohm = r.num("winding_resistance_ohm");
    m.winding_inductance_h = r.num("winding_inductance_h");
    m.gear_ratio = r.num("gear_ratio");
    m.gear_efficiency = r.num("gear_efficiency");
    m.rotor_inertia_kg_m2 = r.num("rotor_inertia_kg_m2");
    m.coulomb_friction_nm = r.num("coulomb_friction_nm");
    m.viscous_friction_nm_s_per_rad = r.num("viscous_friction_nm_s_per_rad");
    m.current_limit_a = r.num("current_limit_a");
    m.encoder_counts_per_wheel_rev = r.num("encoder_counts_per_wheel_rev");
    m.counter_bits = r.integer("counter_bits");
    r.finish();
  }
  {
    Reader r = root.sub("wheel_pid");
    auto& p = c.wheel_pid;
    p.kp_v_per_rad_s = r.num("kp_v_per_rad_s");
    p.ti_s = r.num("ti_s");
    p.td_s = r.num("td_s");
    p.derivative_filter_tau_s = r.num("derivative_filter_tau_s");
    p.speed_window_s = r.num("speed_window_s");
    r.finish();
  }
  {
    Reader r = root.sub("followers");
    c.followers.counter_bits = r.integer("counter_bits");
    const YAML::Node list = r.get("list");
    if (!list.IsSequence() || list.size() != static_cast<std::size_t>(kNumFollowers)) {
      throw std::runtime_error("omni_sim: config key 'followers.list' must be a list of " +
                               std::to_string(kNumFollowers) + " followers" + r.at(list));
    }
    for (int k = 0; k < kNumFollowers; ++k) {
      Reader f(list[k], "followers.list[" + std::to_string(k) + "]", r.file(), r.lines());
      auto& fp = c.followers.followers[k];
      fp.position_m = f.vec<2>("position_m");
      fp.rolling_direction = f.vec<2>("rolling_direction");
      fp.wheel_diameter_m = f.num("wheel_diameter_m");
      fp.counts_per_rev = f.num("counts_per_rev");
      f.finish();
    }
    r.finish();
  }
  {
    Reader r = root.sub("imu");
    c.imu.rate_hz = r.num("rate_hz");
    c.imu.magnetic_field_world_t = r.vec<3>("magnetic_field_world_t");
    r.finish();
  }
  root.finish();
}

void readNoise(Reader& root, NoiseParams& n) {
  {
    Reader r = root.sub("gyro");
    n.gyro_noise_density_rad_s_sqrt_hz = r.num("noise_density_rad_s_sqrt_hz");
    n.gyro_bias_initial_max_rad_s = r.num("bias_initial_max_rad_s");
    n.gyro_bias_random_walk_rad_s_sqrt_s = r.num("bias_random_walk_rad_s_sqrt_s");
    r.finish();
  }
  {
    Reader r = root.sub("accel");
    n.accel_noise_density_m_s2_sqrt_hz = r.num("noise_density_m_s2_sqrt_hz");
    n.accel_bias_initial_max_m_s2 = r.vec<3>("bias_initial_max_m_s2");
    r.finish();
  }
  {
    Reader r = root.sub("mag");
    n.mag_noise_t = r.num("noise_t");
    n.mag_hard_iron_t = r.vec<3>("hard_iron_t");
    n.mag_soft_iron = r.vec<9>("soft_iron");
    r.finish();
  }
  {
    Reader r = root.sub("follower");
    n.follower_diameter_error_rel = r.num("diameter_error_rel");
    n.follower_slip_mean_rel = r.num("slip_mean_rel");
    n.follower_slip_noise_m_sqrt_m = r.num("slip_noise_m_sqrt_m");
    r.finish();
  }
  root.finish();
}

}  // namespace

void validateSimConfig(const SimConfig& config) {
  validate(config, [&](const std::string&) {
    return config.robot_file.empty() ? std::string() : " (config from " + config.robot_file + ")";
  });
}

SimConfig loadSimConfig(const std::string& robot_yaml, const std::string& noise_profile_or_path) {
  SimConfig c;
  c.robot_file = robot_yaml;

  // Resolve the noise profile: a bare name maps to config/noise/<name>.yaml.
  const bool is_path = noise_profile_or_path.find('/') != std::string::npos ||
                       (noise_profile_or_path.size() > 5 &&
                        noise_profile_or_path.compare(noise_profile_or_path.size() - 5, 5, ".yaml") == 0);
  std::string noise_file = noise_profile_or_path;
  if (!is_path) {
    noise_file = directoryOf(robot_yaml) + "/noise/" + noise_profile_or_path + ".yaml";
    if (!std::ifstream(noise_file)) {
      throw std::runtime_error("omni_sim: unknown noise profile '" + noise_profile_or_path +
                               "' (no file " + noise_file + "; profiles: ideal, realistic, paper-like)");
    }
  }

  std::map<std::string, int> robot_lines;
  std::map<std::string, int> noise_lines;
  {
    Reader root(loadFile(robot_yaml, "robot config"), "", robot_yaml, &robot_lines);
    readRobot(root, c);
  }
  {
    Reader root(loadFile(noise_file, "noise profile"), "", noise_file, &noise_lines);
    readNoise(root, c.noise);
  }
  c.noise.name = noise_profile_or_path;

  validate(c, [&](const std::string& key) {
    const bool noise_key = key.rfind("gyro.", 0) == 0 || key.rfind("accel.", 0) == 0 ||
                           key.rfind("mag.", 0) == 0 || key.rfind("follower.", 0) == 0;
    const auto& lines = noise_key ? noise_lines : robot_lines;
    std::string s = " (file " + (noise_key ? noise_file : robot_yaml);
    const auto it = lines.find(key);
    if (it != lines.end() && it->second >= 0) s += ", line " + std::to_string(it->second + 1);
    return s + ")";
  });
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
