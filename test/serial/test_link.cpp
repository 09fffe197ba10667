// End to end through a pseudo-terminal: SerialRobot <-> omni_mcu_emulator.
// Each test starts its own emulator process; most run the plant faster than
// real time (--speed) to stay within seconds.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "omni_host/backend.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_serial/serial_robot.hpp"
#include "omni_test/emulator_process.hpp"
#include "omni_test/temp_dir.hpp"
#include "route_runner.hpp"

using namespace omni_serial_test;
using omni::serial::SerialOptions;
using omni::serial::SerialRobot;
using namespace omni_test;

namespace {

SerialOptions linkOptions(const std::string& port) {
  SerialOptions o;
  o.port = port;
  o.connect_timeout_s = 10.0;  // a loaded machine may start the emulator slowly
  return o;
}

}  // namespace

TEST(SerialLink, HandshakeInfoAndCleanTelemetry) {
  TempDir dir;
  EmulatorProcess emu({"--speed", "4", "--seed", "3"});
  SerialRobot robot(linkOptions(emu.pty()));
  const omni::RobotInfo& info = robot.info();
  EXPECT_EQ(info.backend, "serial");
  EXPECT_EQ(info.motor_counter_bits, 32);
  EXPECT_EQ(info.follower_counter_bits, 16);
  EXPECT_DOUBLE_EQ(info.motor_counts_per_rev, 38400.0);
  EXPECT_DOUBLE_EQ(info.follower_counts_per_rev, 2000.0);
  EXPECT_DOUBLE_EQ(info.sample_period_s, 0.01);
  omni::SensorSample s, prev;
  int n = 0, imu = 0;
  double az = 0.0;
  for (int i = 0; i < 200; ++i) {
    robot.setWheelSpeeds({1.0, 1.0, 1.0, 1.0});
    ASSERT_TRUE(robot.waitForSample(s, 2.0));
    if (n > 0) {
      EXPECT_EQ(s.sequence, prev.sequence + 1);
      EXPECT_NEAR(s.stamp_s - prev.stamp_s, 0.01, 1e-9);
    }
    imu += s.imu_valid;
    if (s.imu_valid) az += s.imu.accel_m_s2[2];
    prev = s;
    ++n;
  }
  EXPECT_GT(imu, 150);
  EXPECT_NEAR(az / imu, 9.81,
              0.8);  // raw IMU scaled back to SI (realistic: z bias up to 0.785 m/s^2)
  // Spinning in place at 1 rad/s per wheel for ~2 s.
  EXPECT_NEAR(s.wheel_speed_rad_s[0], 1.0, 0.1);
  const auto st = robot.stats();
  EXPECT_EQ(st.samples_lost, 0u);
  EXPECT_EQ(st.frames_lost, 0u);
  EXPECT_EQ(st.parser.dropped(), 0u);
  EXPECT_FALSE(robot.status().fault);
  EXPECT_TRUE(robot.status().connected);
  EXPECT_GT(st.rtt_count, 0u);
}

TEST(SerialLink, BackendFactoryOpensSerial) {
  EmulatorProcess emu({"--speed", "4"});
  omni::host::BackendOptions o;
  o.kind = omni::host::BackendKind::Serial;
  o.port = emu.pty();
  omni::host::Backend b = omni::host::openBackend(o);
  auto& io = b.io;
  ASSERT_TRUE(io);
  EXPECT_FALSE(b.sim);  // no simulation view on hardware
  EXPECT_EQ(io->info().backend, "serial");
  omni::SensorSample s;
  EXPECT_TRUE(io->waitForSample(s, 2.0));
}

TEST(SerialLink, OpenFailsClearly) {
  SerialOptions o;
  o.port = "/nonexistent/ttyOMNI";
  o.connect_timeout_s = 0.3;
  try {
    SerialRobot r(o);
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyOMNI"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  o.port = "/dev/ttyS0";
  o.baud = 12345;
  EXPECT_THROW(SerialRobot r(o), std::runtime_error);
}

TEST(SerialLink, McuWatchdogStopsMotorsWithoutSetPoints) {
  TempDir dir;
  EmulatorProcess emu(
      {"--speed", "4", "--watchdog-ms", "200", "--truth-out", dir.file("truth.txt")});
  SerialRobot robot(linkOptions(emu.pty()));
  omni::SensorSample s;
  for (int i = 0; i < 50; ++i) {
    robot.setWheelSpeeds({5, 5, 5, 5});
    ASSERT_TRUE(robot.waitForSample(s, 2.0));
  }
  EXPECT_GT(std::abs(s.wheel_speed_rad_s[0]), 3.0);
  // The control loop "hangs": no set points, the link itself stays up.
  for (int i = 0; i < 80; ++i) ASSERT_TRUE(robot.waitForSample(s, 2.0));
  EXPECT_NEAR(s.wheel_speed_rad_s[0], 0.0, 0.2);
  EXPECT_TRUE(robot.stats().mcu_flags & omni::protocol::kFlagWatchdogStop);
  EXPECT_FALSE(robot.status().fault);  // telemetry kept flowing: not a link fault
  emu.stop();
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(truth.back().watchdog_trips, 1u);
}

TEST(SerialLink, PidGainsAcceptedAtRestRejectedWhileMoving) {
  EmulatorProcess emu({"--speed", "4"});
  SerialRobot robot(linkOptions(emu.pty()));
  omni::SensorSample s;
  for (int i = 0; i < 10; ++i) {
    robot.setWheelSpeeds({0, 0, 0, 0});
    ASSERT_TRUE(robot.waitForSample(s, 2.0));
  }
  std::string err;
  EXPECT_TRUE(robot.setWheelPidGains(4.0, 0.008, 0.002, 2.0, &err)) << err;
  EXPECT_FALSE(robot.setWheelPidGains(-1.0, 0.008, 0.002, 2.0, &err));
  for (int i = 0; i < 30; ++i) {
    robot.setWheelSpeeds({5, 5, 5, 5});
    ASSERT_TRUE(robot.waitForSample(s, 2.0));
  }
  EXPECT_FALSE(robot.setWheelPidGains(4.0, 0.008, 0.002, 2.0, &err));
  EXPECT_NE(err.find("rest"), std::string::npos) << err;
  EXPECT_NEAR(s.wheel_speed_rad_s[1], 5.0, 0.5);  // loops still run with the new gains
}
