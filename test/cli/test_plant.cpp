// `--plant FILE`: the simulator builds another robot than the host believes
// (omni run and omni mcu-emulator), with the same checks as --config.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "omni_host/backend.hpp"
#include "omni_test/json.hpp"
#include "omni_test/process.hpp"

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kOmni =
    std::string("OMNI_ROBOT_CONFIG_DIR=") + OMNI_TEST_CONFIG_DIR + " " + OMNI_CLI_EXE;

using omni_test::readAll;
using omni_test::shell;

/// robot.yaml with one text replaced, written to a temporary file (outside
/// the config directory: noise profile names still resolve next to --config).
std::string plantFile(const std::string& from, const std::string& to, const std::string& tag) {
  std::string text = readAll(kConfig + "/robot.yaml");
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  std::string path = testing::TempDir() + "/omni_plant_" + tag + ".yaml";
  std::ofstream(path) << text;
  return path;
}

double jsonValue(const std::string& json, const std::string& key) {
  const double v = omni_test::jsonNumber(json, key);
  EXPECT_FALSE(std::isnan(v)) << key << " in " << json;
  return v;
}

// drive_forward ends at (1.25, 1.0) m with yaw 0; the x displacement is
// what follower 1 alone measures. On a plant whose follower 1 is 1 % larger
// than the host believes (58.58 against 58 mm) the host books 0.058 / 0.05858
// of each metre, so it stops when the truth is at 1.25 * 0.05858 / 0.058 =
// 1.2625 m: an odometry drift of 12.5 mm, against ~0 on the configured robot
// (ideal noise, the same seed).
TEST(PlantOption, LargerFollowerOnThePlantShowsAsOdometryDrift) {
  const std::string plant =
      plantFile("      wheel_diameter_m: 0.058     # nominal diameter [m]",
                "      wheel_diameter_m: 0.05858   # 1 % larger than the host believes", "d1");
  std::string same, moved;
  const std::string cmd =
      kOmni + " run " + kConfig + "/waypoints/drive_forward.yaml --noise ideal --json";
  ASSERT_EQ(shell(cmd, same), 0) << same;
  ASSERT_EQ(shell(cmd + " --plant " + plant, moved), 0) << moved;
  const double drift_same = jsonValue(same, "odometry_drift_m");
  const double drift_moved = jsonValue(moved, "odometry_drift_m");
  std::printf("odometry drift: %.4f m on the configured robot, %.4f m on the plant\n", drift_same,
              drift_moved);
  EXPECT_LT(drift_same, 0.001);
  EXPECT_NEAR(drift_moved, 1.25 * (0.05858 / 0.058 - 1.0), 0.0015);
  EXPECT_NEAR(jsonValue(moved, "final_x_m"), 1.25 * 0.05858 / 0.058, 0.002);
}

TEST(PlantOption, BadPlantFileIsExit2NamingTheKey) {
  const std::string plant = plantFile("      wheel_diameter_m: 0.058     # nominal diameter [m]",
                                      "      wheel_diameter_m: -0.058", "bad");
  std::string out;
  EXPECT_EQ(shell(kOmni + " run " + kConfig + "/waypoints/square.yaml --plant " + plant, out), 2)
      << out;
  EXPECT_NE(out.find("followers.list[0].wheel_diameter_m"), std::string::npos) << out;
  EXPECT_NE(out.find(plant + ":"), std::string::npos) << out;  // FILE:LINE:COL
  EXPECT_EQ(
      shell(kOmni + " run " + kConfig + "/waypoints/square.yaml --plant /nonexistent.yaml", out), 2)
      << out;
  EXPECT_NE(out.find("/nonexistent.yaml"), std::string::npos) << out;
  EXPECT_EQ(shell(kOmni + " run " + kConfig +
                      "/waypoints/square.yaml --backend serial --port /dev/null --plant " + plant,
                  out),
            2)
      << out;
  EXPECT_NE(out.find("--plant"), std::string::npos) << out;
}

TEST(PlantOption, McuEmulatorAcceptsAPlant) {
  const std::string plant = plantFile("      wheel_diameter_m: 0.058     # nominal diameter [m]",
                                      "      wheel_diameter_m: 0.05858", "emu");
  std::string out;
  EXPECT_EQ(shell(kOmni + " mcu-emulator --plant " + plant + " --duration 0.2 --speed 20", out), 0)
      << out;
  EXPECT_NE(out.find("/dev/pts/"), std::string::npos) << out;
  const std::string bad = plantFile("  counter_bits: 16", "  counter_bits: 99", "emubad");
  EXPECT_EQ(shell(kOmni + " mcu-emulator --plant " + bad + " --duration 0.2", out), 2) << out;
  EXPECT_NE(out.find("followers.counter_bits"), std::string::npos) << out;
}

// openBackend builds the plant from plant_yaml, and the view reports what
// it built: the plant file's follower 1, not the configured one (ideal
// noise: no drawn term, the truth is the file).
TEST(PlantOption, BackendBuildsThePlantAndReportsItsTruth) {
  const std::string plant = plantFile("      wheel_diameter_m: 0.058     # nominal diameter [m]",
                                      "      wheel_diameter_m: 0.05858", "backend");
  omni::host::BackendOptions o;
  o.robot_yaml = kConfig + "/robot.yaml";
  o.noise = "ideal";
  EXPECT_EQ(omni::host::plantYaml(o), o.robot_yaml);
  const omni::host::Backend configured = omni::host::openBackend(o);
  EXPECT_DOUBLE_EQ(configured.sim->sensorTruth().followers[0].diameter_m, 0.058);
  o.plant_yaml = plant;
  EXPECT_EQ(omni::host::plantYaml(o), plant);
  const omni::host::Backend b = omni::host::openBackend(o);
  const omni::host::SimSensorTruth t = b.sim->sensorTruth();
  EXPECT_DOUBLE_EQ(t.followers[0].diameter_m, 0.05858);
  EXPECT_DOUBLE_EQ(t.followers[0].effective_diameter_m, 0.05858);  // no slip on ideal
  EXPECT_DOUBLE_EQ(t.followers[1].diameter_m, 0.058);
  EXPECT_EQ(t.followers[1].position_m, (std::array<double, 2>{0.2, 0.0}));
  EXPECT_EQ(t.followers[2].rolling_direction, (std::array<double, 2>{0.0, -1.0}));
  EXPECT_EQ(t.gyro_matrix, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_NEAR(t.gyro_full_scale_rad_s, 250.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.gravity_m_s2, 9.80665);
  EXPECT_EQ(t.magnetic_field_world_t, (std::array<double, 3>{3.8e-5, 0.0, 2.3e-5}));
  // With realistic noise the drawn terms come through.
  o.noise = "realistic";
  const omni::host::SimSensorTruth r = omni::host::openBackend(o).sim->sensorTruth();
  EXPECT_NE(r.gyro_matrix[8], 1.0);
  EXPECT_NE(r.followers[1].position_m[0], 0.2);
  EXPECT_NEAR(r.followers[0].effective_diameter_m, r.followers[0].diameter_m / (1.0 - 0.001),
              1e-15);
}

}  // namespace
