// The host's answer to the microcontroller's fault word (omni_host/mcu_faults.hpp):
// the sentences and names, the refusal naming the fault (never a config key),
// and driving on the followers with allow_no_imu, in the drive loop against a
// fake robot.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "fake_robot.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/drive_supervisor.hpp"
#include "omni_host/mcu_faults.hpp"

using omni::Twist2;
using omni::host::assessMcuFaults;
using omni::host::CommandStatus;
using omni::host::DriveState;
using omni::host::DriveSupervisor;
using omni::host::SupervisorConfig;
using omni_host_test::FakeRobot;

namespace {

constexpr std::uint32_t kImu = 1u << 6;  // omni_protocol/faults.hpp kFaultImuMissing
constexpr std::uint32_t kHse = 1u << 0;  // kFaultHseTimeout (a note, not blocking)

bool anyNonZero(const std::array<double, 4>& w) {
  for (double v : w)
    if (v != 0.0) return true;
  return false;
}

}  // namespace

TEST(McuFaults, NamesAndSentencesComeFromTheOneTable) {
  EXPECT_EQ(omni::host::mcuFaultNames(0), "");
  EXPECT_EQ(omni::host::mcuFaultNames(kImu | kHse), "hse_timeout, imu_missing");
  EXPECT_EQ(omni::host::mcuFaultNames(1u << 30), "fault_bit_30");
  EXPECT_EQ(omni::host::mcuFaultSentences(kImu),
            "the microcontroller reports no IMU (MPU-9250 did not answer) [imu_missing]");
}

TEST(McuFaults, TheVerdictRefusesBlockingFaultsAndAllowsOnlyTheImuOnRequest) {
  EXPECT_FALSE(assessMcuFaults(0, false).refuse);
  EXPECT_FALSE(assessMcuFaults(kHse, false).refuse);  // on the internal oscillator: a note
  const auto no_imu = assessMcuFaults(kImu | kHse, false);
  EXPECT_TRUE(no_imu.refuse);
  EXPECT_TRUE(no_imu.imu_missing);
  EXPECT_NE(no_imu.message.find("no IMU (MPU-9250 did not answer)"), std::string::npos);
  EXPECT_NE(no_imu.message.find("--allow-no-imu"), std::string::npos);
  EXPECT_EQ(no_imu.message.find("calibration_time_s"), std::string::npos);
  const auto allowed = assessMcuFaults(kImu, true);
  EXPECT_FALSE(allowed.refuse);
  EXPECT_TRUE(allowed.without_imu);
  const auto runaway = assessMcuFaults(kImu | (1u << 13), true);  // runaway_wheel_2 refuses anyway
  EXPECT_TRUE(runaway.refuse);
  EXPECT_NE(runaway.message.find("runaway_wheel_2"), std::string::npos);
  EXPECT_EQ(runaway.message.find("imu_missing"), std::string::npos);
}

// The missing IMU used to surface as "the gyro bias is not known ...
// estimator.calibration_time_s must exceed ..." after the calibration: now
// the first sample stops the run with the IMU named.
TEST(McuFaults, WithoutTheImuTheDriveLoopRefusesNamingIt) {
  const omni::host::HostConfig cfg = omni_host_test::hostConfig();
  FakeRobot robot{cfg};
  robot.link.mcu_faults = kImu;
  robot.link.mcu_faults_known = true;
  DriveSupervisor sup(cfg, robot);
  EXPECT_EQ(sup.velocity(Twist2{0.1, 0, 0}).status, CommandStatus::kMcuFault);
  omni::host::StepLoop loop;
  loop.who = "omni run";
  try {
    int n = 0;
    omni::host::runUntil(
        sup, robot, cfg, [&] { return ++n > 1000; }, loop);
    FAIL() << "ran with the IMU missing";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("omni run: refusing to drive: the microcontroller reports no IMU"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("calibration_time_s"), std::string::npos) << what;
  }
  for (const auto& w : robot.sent) EXPECT_FALSE(anyNonZero(w));
  const auto r = sup.startRoute({omni::Waypoint{}});
  EXPECT_EQ(r.status, CommandStatus::kMcuFault);
  EXPECT_NE(r.detail.find("imu_missing"), std::string::npos);
}

// allow_no_imu: the calibration ends without a gyro bias (ceil(2 s / 10 ms) =
// 200 samples) and a velocity command moves the robot on the follower
// odometry: 0.2 m/s for 1 s is 0.2 m by the followers (the fake's motion is
// exact), with no IMU sample at all.
TEST(McuFaults, AllowNoImuDrivesOnTheFollowers) {
  const omni::host::HostConfig cfg = omni_host_test::hostConfig();
  FakeRobot robot{cfg};
  robot.link.mcu_faults = kImu;
  robot.link.mcu_faults_known = true;
  SupervisorConfig sc;
  sc.allow_no_imu = true;
  sc.cmd_timeout_s = 0.0;
  DriveSupervisor sup(cfg, robot, sc);
  int samples = 0;
  while (!sup.lastStep().events.calibration_done && samples < 1000) {
    sup.step(0.1);
    ++samples;
  }
  ASSERT_EQ(samples, 200);
  EXPECT_TRUE(sup.drivingWithoutImu());
  EXPECT_FALSE(sup.gyroBiasValid());
  ASSERT_TRUE(sup.velocity(Twist2{0.2, 0, 0}).accepted());
  for (int i = 0; i < 100; ++i) sup.step(0.1);
  EXPECT_EQ(sup.state(), DriveState::kVelocity);
  EXPECT_FALSE(sup.baseState().imu_valid);
  EXPECT_GT(robot.pose.x_m, 0.1);
  EXPECT_NEAR(sup.baseState().estimate.pose.x_m, robot.pose.x_m, 0.01);
  // A blocking fault that appears while driving stops the wheels at once.
  robot.link.mcu_faults |= 1u << 12;  // runaway_wheel_1
  sup.step(0.1);
  EXPECT_FALSE(sup.mcuFaultRefusal().empty());
  EXPECT_FALSE(anyNonZero(sup.lastSetpoints()));
  EXPECT_EQ(sup.velocity(Twist2{0.2, 0, 0}).status, CommandStatus::kMcuFault);
}

// The simulator with its MPU-9250 silent (BackendOptions::sim_imu_absent):
// the firmware core reports imu_missing, the default refuses, and
// allow_no_imu drives 0.2 m/s forward on the follower odometry.
TEST(McuFaults, TheSimulatorWithoutItsImuDrivesOnTheFollowersWhenAllowed) {
  const omni::host::HostConfig cfg = omni_host_test::hostConfig();
  omni::host::BackendOptions bo;
  bo.robot_yaml = cfg.robot_file;
  bo.noise = "ideal";
  bo.sim_imu_absent = true;
  omni::host::Backend b = omni::host::openBackend(bo);
  omni::SensorSample first;
  ASSERT_TRUE(b.io->waitForSample(first, 1.0));  // the firmware's first IMU read
  EXPECT_EQ(b.io->status().mcu_faults, kImu);
  EXPECT_TRUE(b.io->status().mcu_faults_known);
  {
    DriveSupervisor refused(cfg, *b.io);
    EXPECT_EQ(refused.velocity(Twist2{0.2, 0, 0}).status, CommandStatus::kMcuFault);
  }
  SupervisorConfig sc;
  sc.allow_no_imu = true;
  sc.cmd_timeout_s = 0.0;
  DriveSupervisor sup(cfg, *b.io, sc);
  int n = 0;
  while (!sup.lastStep().events.calibration_done && n < 1000) {
    sup.step(1.0);
    ++n;
  }
  ASSERT_TRUE(sup.calibrated());
  const omni::Pose2 start = b.sim->groundTruth().pose;
  ASSERT_TRUE(sup.velocity(Twist2{0.2, 0, 0}).accepted());
  for (int i = 0; i < 100; ++i) sup.step(1.0);
  const omni::Pose2 end = b.sim->groundTruth().pose;
  const double moved_m = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m);
  EXPECT_GT(moved_m, 0.1);  // 0.2 m/s for 1 s, less the ramp-up
  EXPECT_FALSE(sup.baseState().imu_valid);
  EXPECT_NEAR(std::hypot(sup.baseState().estimate.pose.x_m, sup.baseState().estimate.pose.y_m),
              moved_m, 0.02);
}
