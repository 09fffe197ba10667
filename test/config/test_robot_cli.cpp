/// @file test_robot_cli.cpp
/// @brief A robot.yaml the firmware cannot run is a bad configuration for
///        `omni run`: exit 2 with "FILE:LINE:COL: key ... allowed ...",
///        before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "omni_test/process.hpp"

namespace {

namespace fs = std::filesystem;
using omni_test::q;
using omni_test::readAll;
using omni_test::shell;

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

TEST(RobotYamlInOmniRun, ControlRateOfAFractionalMicrosecondTickIsExit2WithLineAndColumn) {
  const std::string dir = testing::TempDir() + "/omni_robot_cli_3khz";
  fs::remove_all(dir);
  fs::create_directories(dir + "/noise");
  for (const char* p : {"ideal", "realistic", "paper-like"}) {
    fs::copy_file(kConfig + "/noise/" + p + ".yaml", dir + "/noise/" + p + ".yaml");
  }
  std::string text = readAll(kConfig + "/robot.yaml");
  const std::string from = "control_rate_hz: 1000 ";
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), "control_rate_hz: 3000 ");
  const std::string robot = dir + "/robot.yaml";
  std::ofstream(robot) << text;

  std::string out;
  const int rc = shell("OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " + q(OMNI_CLI_EXE) + " run " +
                           q(kConfig + "/waypoints/square.yaml") + " --config " + q(robot) +
                           " --out " + q(dir + "/out"),
                       out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find(robot + ":9:20: key 'simulation.control_rate_hz' = 3000: allowed [100, 1000]"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir + "/out/paper-square.csv")) << "ran despite the bad robot.yaml";
}

}  // namespace
