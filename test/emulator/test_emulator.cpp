// The emulator process's own behaviour: its exit codes for flags, a signal
// stops the wheels, closes its outputs and exits 130/143; --start must place
// the robot inside the arena.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <string>

#include "omni_serial/serial_robot.hpp"
#include "omni_test/emulator_process.hpp"
#include "omni_test/temp_dir.hpp"

using omni::serial::SerialOptions;
using omni::serial::SerialRobot;
using namespace omni_test;

namespace {

SerialOptions linkOptions(const std::string& port) {
  SerialOptions o;
  o.port = port;
  return o;
}

/// Spins the robot in place through the link (5 rad/s per wheel, ~1 rad/s of
/// yaw rate), then signals the emulator while the wheels turn. Returns the
/// exit code; `truth` gets the truth file.
int signalWhileSpinning(int signal, std::vector<TruthLine>& truth, bool& link_gone) {
  TempDir dir;
  const std::string link = dir.file("mcu");
  EmulatorProcess emu({"--speed", "4", "--truth-out", dir.file("truth.txt"), "--link", link});
  {
    SerialRobot robot(linkOptions(link));
    omni::SensorSample s;
    for (int i = 0; i < 60; ++i) {
      robot.setWheelSpeeds({5, 5, 5, 5});
      if (!robot.waitForSample(s, 2.0)) break;
    }
  }
  const int code = emu.stop(signal);
  truth = readTruth(dir.file("truth.txt"));
  link_gone = access(link.c_str(), F_OK) != 0;
  return code;
}

}  // namespace

TEST(McuEmulator, CliExitCodes) {
  EXPECT_EQ(EmulatorProcess::runToExit({"--help"}), 0);
  EXPECT_EQ(EmulatorProcess::runToExit({"--bogus"}), 2);
  EXPECT_EQ(EmulatorProcess::runToExit({"--drop", "1.5"}), 2);
  EXPECT_EQ(EmulatorProcess::runToExit({"--speed"}), 2);
  EXPECT_EQ(EmulatorProcess::runToExit({"--robot", "/nonexistent.yaml"}), 2);
  EXPECT_EQ(EmulatorProcess::runToExit({"--duration", "0.2", "--speed", "10"}), 0);
}

TEST(McuEmulator, SigtermStopsTheWheelsClosesOutputsAndExits143) {
  std::vector<TruthLine> truth;
  bool link_gone = false;
  EXPECT_EQ(signalWhileSpinning(SIGTERM, truth, link_gone), 143);
  ASSERT_GE(truth.size(), 2u);
  const TruthLine& last_moving = truth[truth.size() - 2];
  const TruthLine& final_line = truth.back();
  EXPECT_EQ(last_moving.kind, 'T');
  EXPECT_GT(std::abs(last_moving.wz), 0.5) << "the robot was not spinning when the signal came";
  EXPECT_EQ(final_line.kind, 'F');
  EXPECT_LT(std::abs(final_line.wz), 0.01);  // left standing still
  EXPECT_LT(std::hypot(final_line.vx, final_line.vy), 0.005);
  EXPECT_LT(final_line.t - last_moving.t, 2.5);
  EXPECT_TRUE(link_gone) << "--link symlink left behind";
}

TEST(McuEmulator, SigintExits130) {
  std::vector<TruthLine> truth;
  bool link_gone = false;
  EXPECT_EQ(signalWhileSpinning(SIGINT, truth, link_gone), 130);
  ASSERT_FALSE(truth.empty());
  EXPECT_LT(std::abs(truth.back().wz), 0.01);
  EXPECT_TRUE(link_gone);
}

// Arena 2.4 m x 2.4 m, footprint radius 0.298 m (0.55 m octagon, 0.161 m
// cuts): the centre must lie within +-0.902 m of the arena centre.
TEST(McuEmulator, StartOutsideTheArenaOrNonFiniteIsRefused) {
  std::string err;
  EXPECT_EQ(EmulatorProcess::runToExit({"--start", "1.0,0", "--duration", "0.1"}, &err), 2);
  EXPECT_NE(err.find("--start 1,0"), std::string::npos) << err;
  EXPECT_NE(err.find("allowed x in [-0.902, 0.902]"), std::string::npos) << err;
  err.clear();
  EXPECT_EQ(EmulatorProcess::runToExit({"--start", "0,-5,90", "--duration", "0.1"}, &err), 2);
  EXPECT_NE(err.find("does not fit the arena"), std::string::npos) << err;
  for (const char* bad : {"nan,0", "0,inf", "0,0,nan", "1e999,0"}) {
    err.clear();
    EXPECT_EQ(EmulatorProcess::runToExit({"--start", bad, "--duration", "0.1"}, &err), 2) << bad;
    EXPECT_NE(err.find("--start"), std::string::npos) << err;
  }
  EXPECT_EQ(
      EmulatorProcess::runToExit({"--start", "0.9,-0.9,45", "--duration", "0.1", "--speed", "10"}),
      0);
}
