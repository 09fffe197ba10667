// rostest (teleop.test): omni_teleop driven through a real terminal. A private
// tmux server runs the teleop; keys go in with `tmux send-keys`, the screen is
// read with `capture-pane`; the sim driver's odometry (judged on its stamps)
// shows what the keys did. cmd_vel_timeout is driver.yaml's 0.25 s, so a
// single key press that drives for seconds proves the 10 Hz republishing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "ros_test_util.hpp"

using namespace omni_test;

namespace {

const std::string kSocket = "omni_teleop_test_" + std::to_string(getpid());

/// Runs tmux on the private socket with `args` (an argument vector, no shell)
/// and returns its stdout.
std::string tmux(const std::vector<std::string>& args) {
  int out[2];
  if (pipe(out) != 0) return "";
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    std::vector<char*> argv{const_cast<char*>("tmux"), const_cast<char*>("-L"),
                            const_cast<char*>(kSocket.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp("tmux", argv.data());
    _exit(127);
  }
  close(out[1]);
  std::string text;
  std::array<char, 4096> buf{};
  ssize_t n;
  while ((n = read(out[0], buf.data(), buf.size())) > 0)
    text.append(buf.data(), static_cast<std::size_t>(n));
  close(out[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  return text;
}

std::string screen() { return tmux({"capture-pane", "-p", "-t", "teleop"}); }
void key(const std::string& k) { tmux({"send-keys", "-t", "teleop", "-l", k}); }

struct Teleop {
  explicit Teleop(const std::string& params) {
    tmux({"kill-server"});
    tmux({"new-session", "-d", "-s", "teleop", "-x", "110", "-y", "40",
          std::string(OMNI_TELEOP) + " " + params});
  }
  ~Teleop() { tmux({"kill-server"}); }
};

double meanOver(OdomRecorder& odom, const ros::Time& from, const ros::Time& to, int axis) {
  double vx, vy, wz;
  const auto w = odom.stamped(from, to);
  meanTwist(w, vx, vy, wz);
  return w.size() < 20 ? 1e9 : axis == 0 ? vx : axis == 1 ? vy : wz;
}

}  // namespace

TEST(Teleop, KeysDriveTheSimRobotThroughATerminal) {
  ros::NodeHandle nh;
  OdomRecorder odom(nh, "odom");
  ASSERT_TRUE(waitFor([&] { return odom.count() > 300; }, 90.0)) << "no odom (calibration)";
  // ~key_timeout 0: each command is held until the next key (no auto-repeat in tmux).
  Teleop t("_key_timeout:=0 _speed:=0.3 _turn:=1.0");
  ASSERT_TRUE(waitFor([] { return screen().find("speed step") != std::string::npos; }, 60.0))
      << screen();
  const std::string help = screen();
  EXPECT_NE(help.find("i / ,  forward / back"), std::string::npos) << help;
  EXPECT_NE(help.find("J / L  strafe left / right"), std::string::npos) << help;

  // One press of 'i': forward at 0.3 m/s for 2 s, eight watchdog timeouts long.
  key("i");
  ros::Time t0 = ros::Time::now();
  ros::WallDuration(2.0).sleep();
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(0.8), t0 + ros::Duration(2.0), 0), 0.3, 0.015);
  EXPECT_NE(screen().find("vx +0.30  vy +0.00 m/s  wz +0.00 rad/s"), std::string::npos) << screen();

  // 'k' stops; 'q' is +10 %: 0.33 m/s shown on the screen.
  key("k");
  ros::WallDuration(0.8).sleep();
  t0 = ros::Time::now();
  key("q");
  ros::WallDuration(0.5).sleep();
  EXPECT_NEAR(meanOver(odom, t0, ros::Time::now(), 0), 0.0, 0.005);
  EXPECT_NE(screen().find("speed step 0.33 m/s"), std::string::npos) << screen();

  // Shift-J strafes left at the new speed, shift-L back.
  key("J");
  t0 = ros::Time::now();
  ros::WallDuration(1.6).sleep();
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(0.6), t0 + ros::Duration(1.6), 1), 0.33, 0.0165);
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(0.6), t0 + ros::Duration(1.6), 0), 0.0, 0.0165);
  key("L");
  ros::WallDuration(1.8).sleep();

  // Shift-U: the diagonal at the speed step, 0.33 m/s along it, so
  // vx = vy = 0.33 / sqrt(2) = 0.233 m/s, shown as sent (it used to send
  // 0.33 on both axes, 0.47 m/s, under "speed 0.33").
  key("U");
  t0 = ros::Time::now();
  ros::WallDuration(1.6).sleep();
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(0.6), t0 + ros::Duration(1.6), 0), 0.233, 0.0165);
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(0.6), t0 + ros::Duration(1.6), 1), 0.233, 0.0165);
  const std::string diagonal = screen();
  EXPECT_NE(diagonal.find("vx +0.23  vy +0.23 m/s"), std::string::npos) << diagonal;
  // One status line redrawn in place, not one line per key (help + 1).
  std::size_t lines = 0;
  for (std::size_t at = diagonal.find("rad/s  speed step"); at != std::string::npos;
       at = diagonal.find("rad/s  speed step", at + 1))
    ++lines;
  EXPECT_EQ(lines, 1u) << diagonal;
  key(">");  // back along the diagonal
  ros::WallDuration(1.6).sleep();
  key("k");
  ros::WallDuration(0.8).sleep();
}

TEST(Teleop, LettingGoStopsTheRobot) {
  ros::NodeHandle nh;
  OdomRecorder odom(nh, "odom");
  ASSERT_TRUE(waitFor([&] { return odom.count() > 10; }, 30.0));
  // Default ~key_timeout (0.6 s): one press of 'j' turns until 0.6 s after it, then stops.
  Teleop t(
      "_turn:=1.0 _key_timeout:=0.6");  // private parameters persist on the master: set it again
  ASSERT_TRUE(waitFor([] { return screen().find("speed step") != std::string::npos; }, 60.0))
      << screen();
  key("j");
  const ros::Time t0 = ros::Time::now();
  ros::WallDuration(2.0).sleep();
  const auto w = odom.stamped(t0, t0 + ros::Duration(0.6));
  double peak = 0.0;
  for (const auto& o : w) peak = std::max(peak, o.msg.twist.twist.angular.z);
  EXPECT_GT(peak, 0.9) << "'j' did not turn the robot";
  EXPECT_NEAR(meanOver(odom, t0 + ros::Duration(1.4), t0 + ros::Duration(2.0), 2), 0.0, 0.02)
      << "still turning:\n"
      << screen();
  key("\x03");  // Ctrl-C quits the teleop (raw terminal)
  EXPECT_TRUE(waitFor([] { return screen().find("speed step") == std::string::npos; }, 10.0))
      << screen();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_teleop");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
