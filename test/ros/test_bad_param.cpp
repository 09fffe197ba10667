// rostest (bad_param.test): a bad parameter makes omni_driver exit with a
// fatal message naming the parameter, its value and the allowed range.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <string>

#include "omni_test/process.hpp"

namespace {

using Result = omni_test::CommandResult;

/// Runs the driver as node `name` (its private parameters already set) and
/// returns its exit code and output. The driver exits at once on a bad
/// parameter; `timeout 60` guards against a driver that would keep running.
Result runDriver(const std::string& name) {
  return omni_test::run(std::string("timeout 60 ") + OMNI_DRIVER_EXECUTABLE + " __name:=" + name);
}

void expectContains(const std::string& s, const std::string& what) {
  EXPECT_NE(s.find(what), std::string::npos) << "'" << what << "' not in:\n" << s;
}

}  // namespace

TEST(BadParameter, NegativeWatchdogTimeout) {
  ros::param::set("/bad_timeout/cmd_vel_timeout", -1.0);
  const Result r = runDriver("bad_timeout");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "FATAL");
  expectContains(r.output, "'~cmd_vel_timeout' = -1");
  expectContains(r.output, "[0, 10]");
}

TEST(BadParameter, UnknownBackend) {
  ros::param::set("/bad_backend/backend", std::string("usb"));
  const Result r = runDriver("bad_backend");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~backend' = 'usb'");
  expectContains(r.output, "sim, serial");
}

TEST(BadParameter, WrongType) {
  ros::param::set("/bad_type/publish_tf", std::string("maybe"));
  const Result r = runDriver("bad_type");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~publish_tf'");
  expectContains(r.output, "expected true or false");
}

TEST(BadParameter, FrameWithLeadingSlash) {
  ros::param::set("/bad_frame/odom_frame", std::string("/odom"));
  const Result r = runDriver("bad_frame");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~odom_frame' = '/odom'");
}

TEST(BadParameter, InitialPoseOutsideTheArena) {
  ros::param::set("/bad_pose/sim/initial_pose", std::vector<double>{5.0, 0.0, 0.0});
  const Result r = runDriver("bad_pose");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~sim/initial_pose'");
  expectContains(r.output, "inside the arena");
}

TEST(BadParameter, MissingConfigFile) {
  ros::param::set("/bad_file/robot_config", std::string("/nonexistent/robot.yaml"));
  const Result r = runDriver("bad_file");
  EXPECT_EQ(r.exit_code, 1);
  expectContains(r.output, "/nonexistent/robot.yaml");
}

TEST(BadParameter, CalibrationFileOfAnotherFormat) {
  const std::string path = testing::TempDir() + "/bad_param_calibration.yaml";
  {
    std::ofstream out(path);
    out << "format: omni_robot calibration 2\n";
  }
  ros::param::set("/bad_calibration/calibration_file", path);
  const Result r = runDriver("bad_calibration");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~calibration_file' = '" + path + "'");
  expectContains(r.output, path + ":1:9: key 'format' = 'omni_robot calibration 2'");
}

TEST(BadParameter, PlantFileOnlyWithTheSimBackend) {
  ros::param::set("/bad_plant_serial/backend", std::string("serial"));
  ros::param::set("/bad_plant_serial/plant_file", std::string("/tmp/plant.yaml"));
  const Result r = runDriver("bad_plant_serial");
  EXPECT_EQ(r.exit_code, 2);
  expectContains(r.output, "'~plant_file' = '/tmp/plant.yaml'");
  expectContains(r.output, "only with ~backend sim");
}

// ~plant_file reaches the simulator: a bad drawn value in it (the shipped
// example with one diameter made negative) stops the node naming the key.
TEST(BadParameter, PlantFileWithABadDrawnValue) {
  std::string text = omni_test::readAll(OMNI_TEST_CONFIG_DIR "/robots/example_plant.yaml");
  const auto at = text.find("      diameter_m: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "      diameter_m: -0.058");
  const std::string path = testing::TempDir() + "/bad_param_plant.yaml";
  std::ofstream(path) << text;
  ros::param::set("/bad_plant/plant_file", path);
  const Result r = runDriver("bad_plant");
  EXPECT_NE(r.exit_code, 0);
  expectContains(r.output, path + ":");
  expectContains(r.output, "drawn.followers[0].diameter_m");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_param");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
