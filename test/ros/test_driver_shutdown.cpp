// rostest (driver_shutdown.test): the driver sends a stop on shutdown (a
// driver that just dies leaves the wheels turning until the MCU's watchdog). omni_driver runs with
// the serial backend against omni_mcu_emulator (a pty), drives at 0.3 m/s, and is sent SIGTERM or
// SIGINT while moving. The emulator's truth file counts its watchdog trips: a driver that died
// without a stop leaves the last set point on the MCU until its 500 ms watchdog stops the motors
// (one trip); a clean stop leaves zero trips and the robot at rest.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "omni_test/emulator_process.hpp"
#include "omni_test/temp_dir.hpp"
#include "ros_test_util.hpp"

using namespace omni_test;

namespace {

pid_t startDriver(const std::string& ns, const std::string& pty) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string ns_arg = "__ns:=" + ns, port_arg = "_serial/port:=" + pty;
    execl(OMNI_DRIVER_EXECUTABLE, OMNI_DRIVER_EXECUTABLE, "__name:=omni_driver", ns_arg.c_str(),
          "_backend:=serial", port_arg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// waitpid with a timeout; returns the raw status or -1 (then kills it).
int waitExit(pid_t pid, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  int st = 0;
  while (ros::WallTime::now() < end) {
    if (waitpid(pid, &st, WNOHANG) == pid) return st;
    ros::WallDuration(0.02).sleep();
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

void stopOnSignal(int sig, const std::string& ns) {
  TempDir dir;
  const std::string truth = dir.file("truth.txt");
  EmulatorProcess emu({"--noise", "ideal", "--truth-out", truth});
  ros::NodeHandle nh;
  OdomRecorder odom(nh, ns + "/odom");
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>(ns + "/cmd_vel", 10);
  const pid_t driver = startDriver(ns, emu.pty());
  ASSERT_GT(driver, 0);
  // Gyro calibration (2 s of samples), then drive.
  ASSERT_TRUE(waitFor([&] { return odom.count() > 300; }, 90.0))
      << "no odom from the serial driver";
  waitForSubscribers(cmd);
  bool moving = false;
  for (int attempt = 0; attempt < 3 && !moving; ++attempt) {
    drive(cmd, 0.3, 0.0, 0.0, 1.0);
    nav_msgs::Odometry o;
    moving = odom.last(o) && o.twist.twist.linear.x > 0.2;
  }
  ASSERT_TRUE(moving) << "the robot did not drive before the signal";
  // Still streaming when the signal comes: the last set point is 0.3 m/s.
  drive(cmd, 0.3, 0.0, 0.0, 0.1);
  ASSERT_EQ(kill(driver, sig), 0);
  const int st = waitExit(driver, 20.0);
  ASSERT_NE(st, -1) << "the driver did not exit within 20 s of signal " << sig;
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "status " << st;
  // Longer than the emulator's 500 ms watchdog: a missing stop would trip it.
  ros::WallDuration(1.5).sleep();
  emu.stop();
  const auto lines = readTruth(truth);
  ASSERT_FALSE(lines.empty());
  double max_vx = 0.0;
  for (const auto& l : lines) max_vx = std::max(max_vx, l.vx);
  EXPECT_GT(max_vx, 0.2) << "the emulated robot never moved";
  const auto& last = lines.back();
  EXPECT_EQ(last.watchdog_trips, 0u)
      << "the MCU watchdog had to stop the wheels after signal " << sig;
  EXPECT_NEAR(last.vx, 0.0, 0.01);
}

}  // namespace

TEST(DriverShutdown, SigtermLeavesTheWheelsStill) { stopOnSignal(SIGTERM, "/shutdown_term"); }

TEST(DriverShutdown, SigintLeavesTheWheelsStill) { stopOnSignal(SIGINT, "/shutdown_int"); }

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_driver_shutdown");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
