// SimRobot runs the firmware core (SITL): the same watchdog and clamp as the
// serial backend's microcontroller, seen through RobotIO.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omni_protocol/protocol.hpp"
#include "sim_test_util.hpp"

using namespace omni;
using namespace omni::sim;
using namespace omni::sim::test;

// One set point of 5 rad/s and no more: the firmware keeps it 500 ms, then
// stops the wheels (WATCHDOG_STOP, one trip); the wheels come to rest.
TEST(SimFirmware, WatchdogStopsWheelsLeftWithoutSetPoints) {
  const SimConfig cfg = load("ideal");
  SimRobot robot(cfg, 1);
  robot.setWheelSpeeds({5, 5, 5, 5});
  SensorSample s;
  for (int i = 0; i < 49; ++i) robot.waitForSample(s, 1.0);  // 490 ms
  EXPECT_NEAR(s.wheel_speed_rad_s[0], 5.0, 0.3);
  EXPECT_EQ(robot.firmwareFlags() & protocol::kFlagWatchdogStop, 0);
  for (int i = 0; i < 50; ++i) robot.waitForSample(s, 1.0);  // to 990 ms
  EXPECT_NE(robot.firmwareFlags() & protocol::kFlagWatchdogStop, 0);
  EXPECT_EQ(robot.watchdogTrips(), 1u);
  EXPECT_NEAR(s.wheel_speed_rad_s[0], 0.0, 0.05);
  bool counted = false;
  const LinkStatus st = robot.status();
  for (int k = 0; k < st.num_counters; ++k)
    if (std::string(st.counters[k].name) == "mcu_watchdog_trips")
      counted = st.counters[k].value == 1;
  EXPECT_TRUE(counted);
}

// robot.yaml's no-load wheel speed: 24 V / (0.038 V s/rad * 19.2) = 32.89 rad/s.
// A 40 rad/s set point is clamped to 32.888 (16444 LSB of 2 mrad/s) and counted.
TEST(SimFirmware, SetPointsBeyondTheNoLoadSpeedAreClamped) {
  const SimConfig cfg = load("ideal");
  SimRobot robot(cfg, 1);
  SensorSample s;
  robot.setWheelSpeeds({40, -40, 1, 0});
  robot.waitForSample(s, 1.0);
  EXPECT_NE(robot.firmwareFlags() & protocol::kFlagSetpointClamped, 0);
  EXPECT_EQ(robot.setpointsClamped(), 1u);
  robot.setWheelSpeeds({1, 1, 1, 1});
  robot.waitForSample(s, 1.0);
  EXPECT_EQ(robot.firmwareFlags() & protocol::kFlagSetpointClamped, 0);
  EXPECT_EQ(robot.setpointsClamped(), 1u);
}

// Samples are the firmware's TELEMETRY in protocol units: wheel speeds on
// the 2 mrad/s grid, IMU on the MPU-9250's LSBs.
TEST(SimFirmware, SamplesCarryTheProtocolsUnits) {
  const SimConfig cfg = load("realistic");
  SimRobot robot(cfg, 2);
  SensorSample s;
  for (int i = 0; i < 30; ++i) {
    robot.setWheelSpeeds({3, 3, 3, 3});
    robot.waitForSample(s, 1.0);
  }
  for (int i = 0; i < 4; ++i) {
    const double lsb = s.wheel_speed_rad_s[i] / protocol::kSpeedLsbRadS;
    EXPECT_NEAR(lsb, std::round(lsb), 1e-6);
  }
  const double g = s.imu.gyro_rad_s[2] / protocol::kGyroLsbRadS;
  EXPECT_NEAR(g, std::round(g), 1e-6);
  EXPECT_DOUBLE_EQ(s.stamp_s, 0.3);
}
