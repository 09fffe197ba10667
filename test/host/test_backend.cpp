// The backend factory's kinds and the simulated backend's pacing and locking
// (omni_host/backend.hpp, paced_robot_io.hpp), and the per-axis gyro mean
// the controller learns at standstill (base_controller.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "fake_robot.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/base_controller.hpp"
#include "omni_host/paced_robot_io.hpp"

namespace omni {
namespace host {
namespace {

using Clock = std::chrono::steady_clock;

TEST(BackendKind, ParsesBothKindsAndNamesTheOptionOtherwise) {
  EXPECT_EQ(parseBackendKind("sim", "--backend"), BackendKind::Sim);
  EXPECT_EQ(parseBackendKind("serial", "--backend"), BackendKind::Serial);
  EXPECT_STREQ(toString(BackendKind::Sim), "sim");
  EXPECT_STREQ(toString(BackendKind::Serial), "serial");
  try {
    parseBackendKind("usb", "parameter '~backend'");
    FAIL() << "usb accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "parameter '~backend' = 'usb': allowed values: sim, serial");
  }
}

TEST(PacedRobotIO, UnpacedRunsAsFastAsTheInnerBackend) {
  PacedRobotIO io(std::make_unique<omni_host_test::FakeRobot>(omni_host_test::hostConfig()), false,
                  0.0);
  SensorSample s;
  const auto t0 = Clock::now();
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(io.waitForSample(s, 1.0));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 0.5);  // 1 s if paced
}

TEST(PacedRobotIO, PacedFollowsTheWallClockGrid) {
  PacedRobotIO io(std::make_unique<omni_host_test::FakeRobot>(omni_host_test::hostConfig()), true,
                  0.001);
  SensorSample s;
  const auto t0 = Clock::now();
  for (int i = 0; i < 31; ++i) ASSERT_TRUE(io.waitForSample(s, 1.0));
  // 30 periods of 10 ms after the first sample, less the margin.
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(elapsed, 0.30 - 0.001 - 1e-4);
  EXPECT_LT(elapsed, 0.60);  // loaded machine: generous
}

// A set point sent while the loop sleeps towards the next grid point is not
// held up by it (the sleep is outside the lock).
TEST(PacedRobotIO, SetPointsDoNotWaitForThePacing) {
  PacedRobotIO io(std::make_unique<omni_host_test::FakeRobot>(omni_host_test::hostConfig()), true,
                  0.0);
  io.setPacing(true);
  std::atomic<bool> stop{false};
  std::thread loop([&] {
    SensorSample s;
    while (!stop) io.waitForSample(s, 1.0);
  });
  double worst_s = 0.0;
  for (int i = 0; i < 50; ++i) {
    const auto t0 = Clock::now();
    io.setWheelSpeeds({0.1, 0.1, 0.1, 0.1});
    worst_s = std::max(worst_s, std::chrono::duration<double>(Clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::microseconds(1300));
  }
  stop = true;
  loop.join();
  EXPECT_LT(worst_s, 0.005);  // a period is 10 ms
}

TEST(SimBackend, RealtimeIsPacedAndTheViewIsSerialisedWithTheLoop) {
  BackendOptions o;
  o.robot_yaml = omni_host_test::hostConfig().robot_file;
  o.noise = "ideal";
  o.realtime = true;
  Backend b = openBackend(o);
  ASSERT_TRUE(b.sim);
  const double period_s = b.io->info().sample_period_s;
  std::atomic<bool> stop{false};
  std::atomic<int> samples{0};
  std::thread loop([&] {
    SensorSample s;
    while (!stop) {
      if (b.io->waitForSample(s, 1.0)) ++samples;
    }
  });
  const auto t0 = Clock::now();
  for (int i = 0; i < 200; ++i) {  // from this thread meanwhile: set points, truth, placing
    b.io->setWheelSpeeds({1.0, 1.0, 1.0, 1.0});
    EXPECT_TRUE(std::isfinite(b.sim->groundTruth().pose.x_m));
    if (i % 50 == 0) b.sim->resetPose(Pose2{});
    std::this_thread::sleep_for(std::chrono::microseconds(1000));
  }
  stop = true;
  loop.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LE(samples.load(), static_cast<int>(elapsed / period_s) + 2);  // not faster than real time
  EXPECT_GT(samples.load(), 0);
}

TEST(StandstillGyroMean, MeanOfTheFirstHeldStillStretchKnownWhenItEnds) {
  StandstillGyroMean m;
  ImuReading imu;
  imu.gyro_rad_s = {0.01, -0.02, 0.03};
  m.update(imu, false, true);  // no IMU reading: not counted
  for (int i = 0; i < 3; ++i) m.update(imu, true, true);
  imu.gyro_rad_s = {0.03, -0.04, 0.05};
  m.update(imu, true, true);
  EXPECT_FALSE(m.known());
  EXPECT_EQ(m.samples(), 4u);
  EXPECT_EQ(m.biasRadS()[0], 0.0);
  m.update(imu, true, false);  // the robot moves: the stretch ends
  ASSERT_TRUE(m.known());
  EXPECT_NEAR(m.biasRadS()[0], 0.015, 1e-12);
  EXPECT_NEAR(m.biasRadS()[1], -0.025, 1e-12);
  EXPECT_NEAR(m.biasRadS()[2], 0.035, 1e-12);
  imu.gyro_rad_s = {1.0, 1.0, 1.0};
  m.update(imu, true, true);  // later standstills do not change it
  EXPECT_NEAR(m.biasRadS()[0], 0.015, 1e-12);
  EXPECT_EQ(m.samples(), 4u);
}

TEST(StandstillGyroMean, NothingKnownWithoutAHeldStillSample) {
  StandstillGyroMean m;
  m.update(ImuReading{}, true, false);
  EXPECT_FALSE(m.known());
}

// The supervisor's calibration is the controller's first held-still stretch.
TEST(StandstillGyroMean, TheControllerLearnsItOverTheCalibration) {
  const HostConfig cfg = omni_host_test::hostConfig();
  omni_host_test::FakeRobot robot(cfg);
  robot.gyro_bias_rad_s = 0.02;
  BaseController c(cfg, robot.info());
  SensorSample s;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(robot.waitForSample(s, 1.0));
    c.update(s, true);
  }
  EXPECT_FALSE(c.standstillGyroMean().known());
  ASSERT_TRUE(robot.waitForSample(s, 1.0));
  c.update(s, false);
  ASSERT_TRUE(c.standstillGyroMean().known());
  EXPECT_NEAR(c.standstillGyroMean().biasRadS()[2], 0.02, 1e-12);
  c.reset(Pose2{});  // odometry restarts; the sensor's bias stays
  EXPECT_TRUE(c.standstillGyroMean().known());
}

}  // namespace
}  // namespace host
}  // namespace omni
