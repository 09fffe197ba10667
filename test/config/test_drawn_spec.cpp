/// @file test_drawn_spec.cpp
/// @brief robot.yaml's optional drawn: section (a plant file's systematic
///        terms, `omni plant`; docs/simulator.md): absent is empty; written
///        by formatDrawnSection it reads back exactly; every bad value is
///        refused as "FILE:LINE:COL: key 'drawn.a.b' = VALUE: allowed RANGE",
///        in a file and in a spec built in code alike.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <string>

#include "omni_config/config_error.hpp"
#include "omni_config/robot_spec.hpp"

namespace omni {
namespace config {
namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

std::string robotText() {
  std::ifstream in(kConfig + "/robot.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Terms near the shipped robot's nominal followers, with numbers that need
/// all 17 digits.
DrawnSpec someDrawn() {
  const RobotSpec nominal = parseRobotSpec(robotText(), "robot.yaml");
  DrawnSpec d;
  d.gyro_sensitivity = {1.0 + 0.1 / 3.0, 0.01, -0.02, 0.0, 0.97, 1e-3, 0.0, 0.0, 1.0 / 1.01};
  d.gyro_nonlinearity_rel_fs = {1e-3 / 7.0, -4e-4, 0.0};
  d.gyro_bias_initial_rad_s = {0.08, -0.0123456789012345, 0.05};
  d.accel_sensitivity = {1.02, 0.0, 0.0, 0.0, 0.99, 0.0, 0.015, 0.0, 1.0};
  d.accel_bias_m_s2 = {0.3, -0.2, 0.7};
  d.mag_hard_iron_t = {1e-5 / 3.0, -2e-6, 0.0};
  d.mag_soft_iron = {1.05, 0.02, 0.0, 0.02, 0.98, 0.0, 0.0, 0.0, 1.0};
  for (std::size_t k = 0; k < kNumFollowers; ++k) {
    const FollowerSpec& f = nominal.followers.followers[k];
    const double a = 0.01 * static_cast<double>(k + 1) / 3.0;
    d.followers[k].position_m = {f.position_m[0] + 0.003, f.position_m[1] - 0.001 / 3.0};
    d.followers[k].rolling_direction = {
        std::cos(a) * f.rolling_direction[0] - std::sin(a) * f.rolling_direction[1],
        std::sin(a) * f.rolling_direction[0] + std::cos(a) * f.rolling_direction[1]};
    d.followers[k].diameter_m = f.wheel_diameter_m * (1.0 + 0.01 / 3.0);
    d.followers[k].slip_mean_rel = 0.001;
  }
  return d;
}

std::string plantText(const DrawnSpec& d) { return robotText() + "\n" + formatDrawnSection(d); }

std::string errorOf(const std::string& text) {
  try {
    parseRobotSpec(text, "plant.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// someDrawn() with one change, written and read: the message.
std::string errorWith(const std::function<void(DrawnSpec&)>& change) {
  DrawnSpec d = someDrawn();
  change(d);
  return errorOf(plantText(d));
}

void expectRefused(const std::string& message, const std::string& key, const std::string& part) {
  EXPECT_TRUE(std::regex_search(
      message, std::regex("^plant\\.yaml:[0-9]+:[0-9]+: key '" +
                          std::regex_replace(key, std::regex("[.\\[\\]]"), "\\$&") + "'")))
      << message;
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

bool sameBits(double a, double b) {
  std::uint64_t ua = 0, ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

TEST(DrawnSpec, AbsentIsEmpty) {
  EXPECT_FALSE(parseRobotSpec(robotText(), "robot.yaml").drawn.has_value());
}

TEST(DrawnSpec, WrittenAndReadBackExactly) {
  const DrawnSpec d = someDrawn();
  const RobotSpec r = parseRobotSpec(plantText(d), "plant.yaml");
  ASSERT_TRUE(r.drawn.has_value());
  const DrawnSpec& b = *r.drawn;
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_TRUE(sameBits(b.gyro_sensitivity[i], d.gyro_sensitivity[i])) << i;
    EXPECT_TRUE(sameBits(b.accel_sensitivity[i], d.accel_sensitivity[i])) << i;
    EXPECT_TRUE(sameBits(b.mag_soft_iron[i], d.mag_soft_iron[i])) << i;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(sameBits(b.gyro_nonlinearity_rel_fs[i], d.gyro_nonlinearity_rel_fs[i])) << i;
    EXPECT_TRUE(sameBits(b.gyro_bias_initial_rad_s[i], d.gyro_bias_initial_rad_s[i])) << i;
    EXPECT_TRUE(sameBits(b.accel_bias_m_s2[i], d.accel_bias_m_s2[i])) << i;
    EXPECT_TRUE(sameBits(b.mag_hard_iron_t[i], d.mag_hard_iron_t[i])) << i;
  }
  for (std::size_t k = 0; k < kNumFollowers; ++k) {
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_TRUE(sameBits(b.followers[k].position_m[a], d.followers[k].position_m[a]));
      EXPECT_TRUE(
          sameBits(b.followers[k].rolling_direction[a], d.followers[k].rolling_direction[a]));
    }
    EXPECT_TRUE(sameBits(b.followers[k].diameter_m, d.followers[k].diameter_m));
    EXPECT_TRUE(sameBits(b.followers[k].slip_mean_rel, d.followers[k].slip_mean_rel));
  }
  EXPECT_NO_THROW(checkRobotSpec(r, "(code)"));
}

TEST(DrawnSpec, BadMatricesAreRefused) {
  expectRefused(errorWith([](DrawnSpec& d) { d.gyro_sensitivity[4] = 1.25; }),
                "drawn.gyro.sensitivity", "1.25 (element [4], row-major): allowed diagonal");
  expectRefused(errorWith([](DrawnSpec& d) { d.accel_sensitivity[1] = -0.15; }),
                "drawn.accel.sensitivity", "element [1], row-major): allowed off-diagonal");
  expectRefused(errorWith([](DrawnSpec& d) {
                  d.mag_soft_iron[8] = std::numeric_limits<double>::quiet_NaN();
                }),
                "drawn.mag.soft_iron[8]", "nan");
  expectRefused(errorWith([](DrawnSpec& d) {
                  d.gyro_bias_initial_rad_s[0] = std::numeric_limits<double>::infinity();
                }),
                "drawn.gyro.bias_initial_rad_s[0]", "'inf'");
  expectRefused(errorWith([](DrawnSpec& d) { d.gyro_nonlinearity_rel_fs[2] = 0.06; }),
                "drawn.gyro.nonlinearity_rel_fs[2]", "[-0.05, 0.05]");
}

TEST(DrawnSpec, FollowersFarFromNominalAreRefused) {
  // robot.yaml: follower 1 nominal 0.058 m; allowed within +-50 %.
  expectRefused(errorWith([](DrawnSpec& d) { d.followers[1].diameter_m = 0.0; }),
                "drawn.followers[1].diameter_m", "= 0: allowed [0.029, 0.087");
  expectRefused(errorWith([](DrawnSpec& d) { d.followers[1].diameter_m = 0.09; }),
                "drawn.followers[1].diameter_m", "= 0.09");
  expectRefused(errorWith([](DrawnSpec& d) {
                  d.followers[0].rolling_direction = {0.9, 0.0};
                }),
                "drawn.followers[0].rolling_direction", "norm 0.9");
  // A unit vector 0.5 rad off the nominal (limit 0.35 rad).
  expectRefused(errorWith([](DrawnSpec& d) {
                  const auto& u = d.followers[2].rolling_direction;
                  d.followers[2].rolling_direction = {std::cos(0.5) * u[0] - std::sin(0.5) * u[1],
                                                      std::sin(0.5) * u[0] + std::cos(0.5) * u[1]};
                }),
                "drawn.followers[2].rolling_direction", "within 0.35 rad of followers.list[2]");
  expectRefused(errorWith([](DrawnSpec& d) { d.followers[0].position_m[1] += 0.03; }),
                "drawn.followers[0].position_m", "within 0.02 m per axis");
  expectRefused(errorWith([](DrawnSpec& d) { d.followers[2].slip_mean_rel = 0.6; }),
                "drawn.followers[2].slip_mean_rel", "[0, 0.5]");
}

TEST(DrawnSpec, MissingUnknownAndShortSectionsAreRefused) {
  const std::string good = plantText(someDrawn());
  auto without = [&](const std::string& line_start) {
    std::string t = good;
    const auto at = t.find(line_start);
    EXPECT_NE(at, std::string::npos) << line_start;
    if (at != std::string::npos) t.erase(at, t.find('\n', at) + 1 - at);
    return errorOf(t);
  };
  const std::string missing = without("    soft_iron:");
  EXPECT_NE(missing.find("drawn.mag.soft_iron"), std::string::npos) << missing;
  std::string unknown = good;
  unknown.replace(unknown.find("  mag:\n"), 7, "  mag:\n    scale_t: 1.0\n");
  EXPECT_NE(errorOf(unknown).find("drawn.mag.scale_t"), std::string::npos) << errorOf(unknown);
  // Two followers instead of three.
  std::string shorter = good;
  const auto last = shorter.rfind("    - position_m:");
  shorter.erase(last);
  EXPECT_NE(errorOf(shorter).find("drawn.followers"), std::string::npos) << errorOf(shorter);
}

// A spec built in code is checked by the same schema.
TEST(DrawnSpec, CodeBuiltSpecIsCheckedToo) {
  RobotSpec r = parseRobotSpec(plantText(someDrawn()), "plant.yaml");
  r.drawn->followers[1].diameter_m = -0.058;
  try {
    checkRobotSpec(r, "(code)");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(code): key 'drawn.followers[1].diameter_m' = -0.058"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace config
}  // namespace omni
