// `omni run` reports a stall: the wheels turn while the followers and the
// gyro say the body is still (omni_host/stall_detector.hpp). The arena check
// keeps every waypoint file's route clear of the walls, so the test takes
// the other way to the same signature: a simulated plant (--plant) whose
// floor has no friction (the wheels spin in place, nothing moves the body),
// the host believing config/robot.yaml. The default floor does not stall the
// same route.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "omni_test/process.hpp"

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kRoute = std::string(OMNI_TEST_DATA_DIR) + "/stall_forward.yaml";
const std::string kOmni =
    std::string("OMNI_ROBOT_CONFIG_DIR=") + OMNI_TEST_CONFIG_DIR + " " + OMNI_CLI_EXE;

/// config/robot.yaml with the floor's friction set to zero, in a fresh directory.
std::string slickRobotYaml() {
  std::ifstream in(kConfig + "/robot.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "floor_friction: 1.0";
  const std::size_t at = yaml.find(key);
  if (at == std::string::npos) return "";
  yaml.replace(at, key.size(), "floor_friction: 0.0");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("omni_stall_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::string path = (dir / "robot.yaml").string();
  std::ofstream(path) << yaml;
  return path;
}

}  // namespace

TEST(Stall, SlickFloorRunReportsAStallInTextAndJson) {
  const std::string robot = slickRobotYaml();
  ASSERT_FALSE(robot.empty()) << "floor_friction: 1.0 not in config/robot.yaml";
  std::string out;
  // Not reached (exit 3): the body never moved.
  EXPECT_EQ(omni_test::shell(kOmni + " run " + omni_test::q(kRoute) + " --plant " +
                                 omni_test::q(robot) + " --noise ideal --json",
                             out),
            3)
      << out;
  EXPECT_NE(out.find("\"stalled\": true"), std::string::npos) << out;
  const std::size_t at = out.find("\"stall_time_s\": ");
  ASSERT_NE(at, std::string::npos) << out;
  // Stalled from soon after the start until the route's budget ran out: seconds.
  EXPECT_GT(std::stod(out.substr(at + 16)), 1.0) << out;
  EXPECT_EQ(omni_test::shell(kOmni + " run " + omni_test::q(kRoute) + " --plant " +
                                 omni_test::q(robot) + " --noise ideal",
                             out),
            3)
      << out;
  EXPECT_NE(out.find("STALLED: wheels turning with the body still for "), std::string::npos) << out;
  std::filesystem::remove_all(std::filesystem::path(robot).parent_path());
}

TEST(Stall, NormalFloorDoesNotStall) {
  std::string out;
  EXPECT_EQ(omni_test::shell(kOmni + " run " + omni_test::q(kRoute) + " --json", out), 0) << out;
  EXPECT_NE(out.find("\"stalled\": false"), std::string::npos) << out;
  EXPECT_NE(out.find("\"stall_time_s\": 0,"), std::string::npos) << out;
}
