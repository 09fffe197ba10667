/// @file test_config.cpp
/// @brief Configuration: the shipped files load; bad configuration fails at
///        start-up with a message naming the key and the file (and the line).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "sim_test_util.hpp"

namespace omni {
namespace sim {
namespace test {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A temporary config directory holding robot.yaml (modified) and the shipped
/// noise profiles, so that profile names still resolve.
struct TempConfig {
  std::string dir;
  std::string robot;
  explicit TempConfig(const std::string& robot_text, const std::string& tag) {
    dir = testing::TempDir() + "omni_sim_cfg_" + tag;
    std::system(("mkdir -p " + dir + "/noise").c_str());
    robot = dir + "/robot.yaml";
    std::ofstream(robot) << robot_text;
    for (const char* p : {"ideal", "realistic", "paper-like"}) {
      std::ofstream(dir + "/noise/" + p + ".yaml")
          << readAll(configDir() + "/noise/" + p + ".yaml");
    }
  }
};

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// Loads and returns the error message ("" if it loaded).
std::string loadError(const std::string& robot, const std::string& noise) {
  try {
    loadSimConfig(robot, noise);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfigLoad, ShippedConfigAndAllProfilesLoad) {
  for (const char* p : {"ideal", "realistic", "paper-like"}) {
    const SimConfig c = load(p);
    EXPECT_EQ(c.noise.name, p);
    EXPECT_DOUBLE_EQ(c.chassis.mass_kg, 8.0);
    EXPECT_DOUBLE_EQ(c.wheels.radius_m, 0.05);
    EXPECT_DOUBLE_EQ(c.wheels.distance_m, 0.24);
    EXPECT_DOUBLE_EQ(c.followers.followers[1].position_m[0], 0.2);
    EXPECT_DOUBLE_EQ(c.followers.followers[2].rolling_direction[1], -1.0);
  }
  // A profile can also be given by path.
  EXPECT_EQ(loadError(robotYaml(), configDir() + "/noise/realistic.yaml"), "");
}

struct BadCase {
  const char* tag;
  const char* from;
  const char* to;
  const char* key;
  bool has_line;
};

// Negative mass, zero wheel radius, a missing key, an unknown key, a wrong
// type, a non-unit follower direction: each message names the key, the file
// and (where YAML gives a mark) the line.
TEST(SimConfigLoad, BadRobotConfigNamesKeyFileAndLine) {
  const std::string base = readAll(robotYaml());
  const BadCase cases[] = {
      {"negmass", "mass_kg: 8.0", "mass_kg: -8.0", "chassis.mass_kg", true},
      {"zeroradius", "radius_m: 0.05", "radius_m: 0.0", "wheels.radius_m", true},
      {"missing", "  gear_ratio: 19.2 ", "  # gear_ratio removed ", "motor.gear_ratio", true},
      {"unknown", "  height_m: 0.10", "  colour: red\n  height_m: 0.10", "chassis.colour", true},
      {"type", "supply_voltage_v: 24.0", "supply_voltage_v: lots", "motor.supply_voltage_v", true},
      {"direction", "rolling_direction: [0.0, 1.0]", "rolling_direction: [0.5, 1.0]",
       "followers.list[1].rolling_direction", true},
      {"rate", "physics_rate_hz: 1000", "physics_rate_hz: 500", "simulation.physics_rate_hz", true},
  };
  for (const auto& c : cases) {
    TempConfig t(replaceOnce(base, c.from, c.to), c.tag);
    const std::string msg = loadError(t.robot, "ideal");
    std::printf("%-10s -> %s\n", c.tag, msg.c_str());
    EXPECT_NE(msg.find("'" + std::string(c.key) + "'"), std::string::npos) << c.tag << ": " << msg;
    EXPECT_NE(msg.find(t.robot), std::string::npos) << c.tag << ": " << msg;
    if (c.has_line) {
      EXPECT_TRUE(std::regex_search(msg, std::regex(":[0-9]+:[0-9]+: key "))) << msg;
    }
  }
}

TEST(SimConfigLoad, UnknownNoiseProfileAndBadNoiseValuesAreNamed) {
  const std::string msg = loadError(robotYaml(), "noisy");
  std::printf("unknown profile -> %s\n", msg.c_str());
  EXPECT_NE(msg.find("'noisy'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("noise/noisy.yaml"), std::string::npos) << msg;

  const std::string noise = replaceOnce(readAll(configDir() + "/noise/realistic.yaml"),
                                        "noise_t: 6.0e-7", "noise_t: -6.0e-7");
  const std::string path = testing::TempDir() + "omni_sim_bad_noise.yaml";
  std::ofstream(path) << noise;
  const std::string m2 = loadError(robotYaml(), path);
  std::printf("bad noise value -> %s\n", m2.c_str());
  EXPECT_NE(m2.find("'mag.noise_t'"), std::string::npos) << m2;
  EXPECT_NE(m2.find(path), std::string::npos) << m2;
  EXPECT_TRUE(std::regex_search(m2, std::regex(":[0-9]+:[0-9]+: key "))) << m2;
}

TEST(SimConfigLoad, MissingFileAndSyntaxErrorAreReported) {
  EXPECT_NE(
      loadError("/nonexistent/robot.yaml", "/nonexistent/n.yaml").find("/nonexistent/robot.yaml"),
      std::string::npos);
  TempConfig t(readAll(robotYaml()) + "\nbroken: [1, 2\n", "syntax");
  const std::string msg = loadError(t.robot, "ideal");
  EXPECT_NE(msg.find(t.robot), std::string::npos) << msg;
  EXPECT_TRUE(std::regex_search(msg, std::regex(":[0-9]+:[0-9]+: YAML syntax error"))) << msg;
}

// A config built in code is validated by the SimRobot constructor too.
TEST(SimConfigLoad, SimRobotRejectsAnInvalidConfigBuiltInCode) {
  SimConfig c = load("ideal");
  c.chassis.mass_kg = -1.0;
  try {
    SimRobot robot(c, 0);
    FAIL() << "constructed with negative mass";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("chassis.mass_kg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace test
}  // namespace sim
}  // namespace omni
