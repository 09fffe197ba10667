// Safety through the emulator: SerialRobot refuses gains the firmware's check
// refuses before sending them (with the allowed kp range), the MCU still
// answers the accepted ones, and the emulator's stop reports rest only once
// it has seen it.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "omni_serial/serial_robot.hpp"
#include "omni_test/emulator_process.hpp"

using omni::serial::SerialOptions;
using omni::serial::SerialRobot;
using namespace omni_test;

namespace {

SerialOptions linkOptions(const std::string& port) {
  SerialOptions o;
  o.port = port;
  // The emulator runs config/robot.yaml (1 ms D filter); the firmware's
  // default model has 2 ms.
  o.wheel_loop.derivative_filter_tau_s = 0.001;
  return o;
}

}  // namespace

TEST(EmulatorSafety, SerialRobotRefusesHostileGainsWithTheAllowedRange) {
  EmulatorProcess emu({"--speed", "4"});
  SerialRobot robot(linkOptions(emu.pty()));
  omni::SensorSample s;
  for (int i = 0; i < 10; ++i) {
    robot.setWheelSpeeds({0, 0, 0, 0});
    ASSERT_TRUE(robot.waitForSample(s, 2.0));
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::string err;
  EXPECT_FALSE(robot.setWheelPidGains(1e6, inf, 0.0, 2.0, &err));
  EXPECT_NE(err.find("refused: gains kp 1e+06"), std::string::npos) << err;
  EXPECT_NE(err.find("kp in (0, 5.8"), std::string::npos) << err;  // P only: (0, 5.89]
  err.clear();
  EXPECT_FALSE(robot.setWheelPidGains(1.0, 1e-30, 0.0, 2.0, &err));
  EXPECT_NE(err.find("no kp"), std::string::npos) << err;
  err.clear();
  EXPECT_FALSE(robot.setWheelPidGains(100.0, 1e-4, 1.0, 2.0, &err));
  EXPECT_NE(err.find("kp in (0, 0.0037"), std::string::npos) << err;
  err.clear();
  EXPECT_FALSE(robot.setWheelPidGains(3e38, 1e-38, 3e38, 2.0, &err));
  EXPECT_NE(err.find("allowed"), std::string::npos) << err;
  err.clear();
  EXPECT_FALSE(robot.setWheelPidGains(4.56, 0.0076, 0.0, 2.0, &err));  // no D: kp <= 2.76
  EXPECT_NE(err.find("kp in [0.03899"), std::string::npos) << err;
  err.clear();
  EXPECT_TRUE(robot.setWheelPidGains(4.56, 0.0076, 0.0019, 2.0, &err)) << err;
}

TEST(EmulatorSafety, StopReportsRestOnlyAfterSeeingIt) {
  std::string err;
  EXPECT_EQ(EmulatorProcess::runToExit({"--duration", "0.2", "--speed", "10", "--verbose"}, &err), 0);
  EXPECT_NE(err.find("stopped: wheels at rest (below 0.01 rad/s)"), std::string::npos) << err;
}
