/// @file test_robot_spec.cpp
/// @brief robot.yaml's one schema (omni_config/robot_spec.hpp): the shipped
///        file reads and round-trips; a bad value of every key family, and
///        what the firmware derives from it, is refused as
///        "FILE:LINE:COL: key 'a.b' = VALUE: allowed RANGE".
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "omni_config/config_error.hpp"
#include "omni_config/robot_spec.hpp"

namespace omni {
namespace config {
namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// The message of parseRobotSpec (empty if it read).
std::string errorOf(const std::string& text) {
  try {
    parseRobotSpec(text, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// ---- the round trip: the spec written back as YAML reads as the same spec.
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
template <std::size_t N>
std::string list(const std::array<double, N>& a) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "]";
}

std::string toYaml(const RobotSpec& r) {
  std::ostringstream y;
  const auto& s = r.simulation;
  y << "simulation:\n  physics_rate_hz: " << num(s.physics_rate_hz)
    << "\n  control_rate_hz: " << num(s.control_rate_hz)
    << "\n  sample_period_s: " << num(s.sample_period_s)
    << "\n  solver_iterations: " << s.solver_iterations
    << "\n  gravity_m_s2: " << num(s.gravity_m_s2) << "\n";
  const auto& a = r.arena;
  y << "arena:\n  size_x_m: " << num(a.size_x_m) << "\n  size_y_m: " << num(a.size_y_m)
    << "\n  wall_height_m: " << num(a.wall_height_m)
    << "\n  wall_thickness_m: " << num(a.wall_thickness_m)
    << "\n  floor_friction: " << num(a.floor_friction)
    << "\n  wall_friction: " << num(a.wall_friction) << "\n";
  const auto& c = r.chassis;
  y << "chassis:\n  mass_kg: " << num(c.mass_kg) << "\n  inertia_kg_m2: " << list(c.inertia_kg_m2)
    << "\n  length_m: " << num(c.length_m) << "\n  width_m: " << num(c.width_m)
    << "\n  corner_cut_m: " << num(c.corner_cut_m) << "\n  height_m: " << num(c.height_m)
    << "\n  ground_clearance_m: " << num(c.ground_clearance_m)
    << "\n  friction: " << num(c.friction) << "\n";
  const auto& w = r.wheels;
  y << "wheels:\n  radius_m: " << num(w.radius_m) << "\n  distance_m: " << num(w.distance_m)
    << "\n  mass_kg: " << num(w.mass_kg) << "\n  friction: " << num(w.friction) << "\n";
  const auto& m = r.motor;
  y << "motor:\n  supply_voltage_v: " << num(m.supply_voltage_v)
    << "\n  voltage_limit_v: " << num(m.voltage_limit_v)
    << "\n  torque_constant_nm_per_a: " << num(m.torque_constant_nm_per_a)
    << "\n  back_emf_v_s_per_rad: " << num(m.back_emf_v_s_per_rad)
    << "\n  winding_resistance_ohm: " << num(m.winding_resistance_ohm)
    << "\n  winding_inductance_h: " << num(m.winding_inductance_h)
    << "\n  gear_ratio: " << num(m.gear_ratio) << "\n  gear_efficiency: " << num(m.gear_efficiency)
    << "\n  rotor_inertia_kg_m2: " << num(m.rotor_inertia_kg_m2)
    << "\n  coulomb_friction_nm: " << num(m.coulomb_friction_nm)
    << "\n  viscous_friction_nm_s_per_rad: " << num(m.viscous_friction_nm_s_per_rad)
    << "\n  current_limit_a: " << num(m.current_limit_a)
    << "\n  encoder_counts_per_wheel_rev: " << num(m.encoder_counts_per_wheel_rev)
    << "\n  counter_bits: " << m.counter_bits << "\n";
  const auto& p = r.wheel_pid;
  y << "wheel_pid:\n  kp_v_per_rad_s: " << num(p.kp_v_per_rad_s) << "\n  ti_s: " << num(p.ti_s)
    << "\n  td_s: " << num(p.td_s)
    << "\n  derivative_filter_tau_s: " << num(p.derivative_filter_tau_s)
    << "\n  speed_window_s: " << num(p.speed_window_s) << "\n";
  y << "followers:\n  counter_bits: " << r.followers.counter_bits << "\n  list:\n";
  for (const auto& f : r.followers.followers) {
    y << "    - position_m: " << list(f.position_m)
      << "\n      rolling_direction: " << list(f.rolling_direction)
      << "\n      wheel_diameter_m: " << num(f.wheel_diameter_m)
      << "\n      counts_per_rev: " << num(f.counts_per_rev) << "\n";
  }
  y << "imu:\n  rate_hz: " << num(r.imu.rate_hz)
    << "\n  magnetic_field_world_t: " << list(r.imu.magnetic_field_world_t) << "\n";
  return y.str();
}

TEST(RobotSpec, ShippedRobotYamlReadsAndRoundTrips) {
  const RobotSpec spec = readRobotSpec(kConfig + "/robot.yaml");
  EXPECT_DOUBLE_EQ(spec.simulation.control_rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(spec.chassis.mass_kg, 8.0);
  EXPECT_DOUBLE_EQ(spec.wheels.radius_m, 0.05);
  EXPECT_DOUBLE_EQ(spec.wheel_pid.kp_v_per_rad_s, 4.56);
  EXPECT_EQ(spec.motor.counter_bits, 32);
  EXPECT_EQ(spec.followers.counter_bits, 16);
  EXPECT_DOUBLE_EQ(spec.followers.followers[2].rolling_direction[1], -1.0);
  EXPECT_DOUBLE_EQ(spec.imu.magnetic_field_world_t[2], 2.3e-5);

  const std::string yaml = toYaml(spec);
  const RobotSpec again = parseRobotSpec(yaml, "round-trip.yaml");
  EXPECT_EQ(toYaml(again), yaml);
  EXPECT_NO_THROW(checkRobotSpec(again, "(round trip)"));
}

struct BadCase {
  const char* from;
  const char* to;
  const char* message;  // after "robot.yaml:LINE:COL: "
};

// One bad value per key family, and per rule the firmware adds.
TEST(RobotSpec, ABadValueOfEveryKeyFamilyNamesFileLineColumnAndRange) {
  const std::string base = readAll(kConfig + "/robot.yaml");
  const BadCase cases[] = {
      {"physics_rate_hz: 1000 ", "physics_rate_hz: 500 ",
       "key 'simulation.physics_rate_hz' = 500: allowed [1000, 100000]"},
      {"solver_iterations: 10 ", "solver_iterations: 0 ",
       "key 'simulation.solver_iterations' = 0: allowed integers [1, 1000]"},
      {"size_x_m: 2.4", "size_x_m: 0",
       "key 'arena.size_x_m' = 0: allowed (0, 100] (no indoor field is larger than 100 m)"},
      {"mass_kg: 8.0", "mass_kg: -8.0", "key 'chassis.mass_kg' = -8: allowed (0, 1000]"},
      {"inertia_kg_m2: [0.208, 0.208, 0.403]", "inertia_kg_m2: [0.208, 0, 0.403]",
       "key 'chassis.inertia_kg_m2[1]' = 0: allowed (0, 1000]"},
      {"corner_cut_m: 0.161", "corner_cut_m: 0.3",
       "key 'chassis.corner_cut_m' = 0.3: allowed [0, 0.274"},
      {"ground_clearance_m: 0.03", "ground_clearance_m: 0.2",
       "key 'chassis.ground_clearance_m' = 0.2: allowed values below the wheel diameter"},
      {"radius_m: 0.05", "radius_m: 2", "key 'wheels.radius_m' = 2: allowed (0, 1]"},
      {"gear_efficiency: 0.8", "gear_efficiency: 1.5",
       "key 'motor.gear_efficiency' = 1.5: allowed [0.001, 1]"},
      {"back_emf_v_s_per_rad: 0.038", "back_emf_v_s_per_rad: 0.01",
       "key 'motor.voltage_limit_v' = 24: allowed values whose no-load wheel speed"},
      {"  counter_bits: 32", "  counter_bits: 40",
       "key 'motor.counter_bits' = 40: allowed integers [8, 32]"},
      {"ti_s: 0.0076", "ti_s: 0", "key 'wheel_pid.ti_s' = 0: allowed (0, inf]"},
      {"speed_window_s: 0.01", "speed_window_s: 0.0105",
       "key 'wheel_pid.speed_window_s' = 0.0105: allowed whole numbers of firmware ticks"},
      {"speed_window_s: 0.01", "speed_window_s: 0.1",
       "key 'wheel_pid.speed_window_s' = 0.1: allowed whole numbers of firmware ticks (1 / "
       "simulation.control_rate_hz = 0.001 s), 1 to 64"},
      {"sample_period_s: 0.01", "sample_period_s: 0.0105",
       "key 'simulation.sample_period_s' = 0.0105: allowed whole numbers of firmware ticks"},
      {"  counter_bits: 16", "  counter_bits: 32",
       "key 'followers.counter_bits' = 32: allowed integers [8, 16]"},
      {"position_m: [0.2, 0.0]", "position_m: [20, 0.0]",
       "key 'followers.list[1].position_m[0]' = 20: allowed [-10, 10]"},
      {"rolling_direction: [0.0, 1.0]", "rolling_direction: [0.5, 1.0]",
       "key 'followers.list[1].rolling_direction' = [0.5, 1] (norm 1.118033988749895): allowed "
       "unit vectors, norm in [0.99999"},
      {"      counts_per_rev: 2000\n    - position_m: [-0.2",
       "      counts_per_rev: 4000\n    - position_m: [-0.2",
       "key 'followers.list[1].counts_per_rev' = 4000: allowed only the value of "
       "followers.list[0].counts_per_rev = 2000"},
      {"rate_hz: 100 ", "rate_hz: 300 ", "key 'imu.rate_hz' = 300: allowed rates that divide"},
      // Every physical value has an upper bound, stated with its reason.
      {"gear_ratio: 19.2 ", "gear_ratio: 1e12 ",
       "key 'motor.gear_ratio' = 1e+12: allowed (0, 1000] (no gearhead of a warehouse drive "
       "exceeds 1000:1"},
      {"gear_ratio: 19.2 ", "gear_ratio: 1000.5 ",
       "key 'motor.gear_ratio' = 1000.5: allowed (0, 1000]"},
      {"mass_kg: 8.0", "mass_kg: 8000", "key 'chassis.mass_kg' = 8000: allowed (0, 1000] (1 t"},
      {"supply_voltage_v: 24.0", "supply_voltage_v: 2400",
       "key 'motor.supply_voltage_v' = 2400: allowed (0, 1000] (no robot battery reaches 1 kV)"},
      {"kp_v_per_rad_s: 4.56", "kp_v_per_rad_s: 1e5",
       "key 'wheel_pid.kp_v_per_rad_s' = 100000: allowed (0, 10000]"},
      {"ti_s: 0.0076", "ti_s: 1e5", "key 'wheel_pid.ti_s' = 100000: allowed (0, 10000] or .inf"},
      {"td_s: 0.0019", "td_s: 19", "key 'wheel_pid.td_s' = 19: allowed [0, 10]"},
      {"magnetic_field_world_t: [3.8e-5, 0.0, 2.3e-5]", "magnetic_field_world_t: [3.8e-5, 0.0, 23]",
       "key 'imu.magnetic_field_world_t[2]' = 23: allowed [-0.001, 0.001] (Earth's field"},
      {"gravity_m_s2: 9.80665", "gravity_m_s2: 98.0665",
       "key 'simulation.gravity_m_s2' = 98.0665: allowed [0, 30]"},
      {"floor_friction: 1.0", "floor_friction: 100",
       "key 'arena.floor_friction' = 100: allowed [0, 10]"},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOf(replaceOnce(base, c.from, c.to));
    std::printf("%s\n", msg.c_str());
    EXPECT_TRUE(std::regex_search(msg, std::regex("^robot\\.yaml:[0-9]+:[0-9]+: key '")))
        << c.to << " -> " << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << c.to << " -> " << msg;
  }
}

TEST(RobotSpec, MissingUnknownAndMistypedKeysAreNamed) {
  const std::string base = readAll(kConfig + "/robot.yaml");
  EXPECT_NE(errorOf(replaceOnce(base, "  gear_ratio: 19.2 ", "  # gone "))
                .find(": key 'motor.gear_ratio': missing"),
            std::string::npos);
  EXPECT_NE(errorOf(replaceOnce(base, "  height_m: 0.10", "  colour: red\n  height_m: 0.10"))
                .find("key 'chassis.colour': unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(replaceOnce(base, "supply_voltage_v: 24.0", "supply_voltage_v: lots"))
                .find("key 'motor.supply_voltage_v' = 'lots': expected a number in (0, "),
            std::string::npos);
}

// The control rate is the firmware's tick rate: its period must be whole
// microseconds, and the rate must divide the physics rate. Both refusals
// point at the value in the file.
TEST(RobotSpec, ControlRateTheFirmwareCannotTickAtIsRefusedAtItsLine) {
  const std::string base = readAll(kConfig + "/robot.yaml");
  EXPECT_EQ(errorOf(replaceOnce(base, "control_rate_hz: 1000 ", "control_rate_hz: 3000 ")),
            "robot.yaml:9:20: key 'simulation.control_rate_hz' = 3000: allowed [100, 1000]");
  const std::string fast = replaceOnce(base, "physics_rate_hz: 1000 ", "physics_rate_hz: 6000 ");
  EXPECT_EQ(errorOf(replaceOnce(fast, "control_rate_hz: 1000 ", "control_rate_hz: 3000 ")),
            "robot.yaml:9:20: key 'simulation.control_rate_hz' = 3000: allowed rates whose "
            "period (the firmware tick) is a whole number of microseconds; 1e6 / 3000 = "
            "333.3333333333333 us");
  EXPECT_EQ(errorOf(replaceOnce(base, "control_rate_hz: 1000 ", "control_rate_hz: 300 ")),
            "robot.yaml:9:20: key 'simulation.control_rate_hz' = 300: allowed rates that divide "
            "simulation.physics_rate_hz = 1000");
}

// One unit-norm tolerance (omni_core's kUnitNormTolerance, 1e-6): a
// direction written with 7 digits is accepted by every reader; one further
// off is refused with its value as written, not rounded to the bound it misses.
TEST(RobotSpec, NearlyUnitDirectionIsAcceptedAndAFarOneRefusedWithItsOwnDigits) {
  const std::string base = readAll(kConfig + "/robot.yaml");
  const std::string near =
      replaceOnce(base, "rolling_direction: [1.0, 0.0]", "rolling_direction: [0.9999996, 0]");
  EXPECT_EQ(errorOf(near), "");
  EXPECT_DOUBLE_EQ(parseRobotSpec(near, "robot.yaml").followers.followers[0].rolling_direction[0],
                   0.9999996);
  const std::string msg = errorOf(
      replaceOnce(base, "rolling_direction: [1.0, 0.0]", "rolling_direction: [0.999998, 0]"));
  EXPECT_EQ(msg.rfind("robot.yaml:77:26: key 'followers.list[0].rolling_direction' = [0.999998, "
                      "0] (norm 0.999998): allowed unit vectors, norm in [0.99999",
                      0),
            0U)
      << msg;
  EXPECT_EQ(msg.find("[1, 1]"), std::string::npos) << msg;
}

// A spec built in code goes through the same schema.
TEST(RobotSpec, ASpecBuiltInCodeIsCheckedByTheSameSchema) {
  RobotSpec spec = readRobotSpec(kConfig + "/robot.yaml");
  EXPECT_NO_THROW(checkRobotSpec(spec, "(code)"));
  spec.chassis.mass_kg = -1.0;
  try {
    checkRobotSpec(spec, "(code)");
    FAIL() << "negative mass accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "(code): key 'chassis.mass_kg' = -1: allowed (0, 1000] (1 t is beyond any "
                 "four-omni-wheel base's rollers)");
  }
  spec = RobotSpec{};
  spec.simulation.control_rate_hz = 3000;
  spec.simulation.physics_rate_hz = 6000;
  try {
    checkRobotSpec(spec, "(code)");
    FAIL() << "3 kHz firmware tick accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(code): key 'simulation.control_rate_hz' = 3000"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace config
}  // namespace omni
