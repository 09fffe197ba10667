// The paper's square and shorter routes driven through the serial link
// (BaseController + WaypointFollower over SerialRobot <-> omni_mcu_emulator),
// compared with the same route on the direct simulator, and under faults:
// corrupted bytes, a 2 s silence, the device disappearing, an MCU reset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omni_serial/serial_robot.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_sim/sim_robot.hpp"
#include "omni_test/emulator_process.hpp"
#include "omni_test/temp_dir.hpp"
#include "route_runner.hpp"

using namespace omni_serial_test;
using omni::serial::SerialOptions;
using omni::serial::SerialRobot;
using namespace omni_test;

namespace {

constexpr double kStartX = -0.6, kStartY = 0.6;  // the square spans the arena's middle 1.2 x 1.2 m
constexpr std::uint64_t kSeed = 11;

SerialOptions linkOptions(const std::string& port, double speed) {
  SerialOptions o;
  o.port = port;
  o.connect_timeout_s = 10.0;
  // The default 0.2 s of robot time, in wall time at the emulator's time scale.
  o.stale_timeout_s = std::max(0.1, 0.2 / speed);
  return o;
}

std::vector<std::string> emulatorArgs(const TempDir& dir, double speed,
                                      std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {
      "--speed",     std::to_string(speed),
      "--seed",      std::to_string(kSeed),
      "--start",     std::to_string(kStartX) + "," + std::to_string(kStartY) + ",0",
      "--truth-out", dir.file("truth.txt")};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

double dist(double x0, double y0, double x1, double y1) { return std::hypot(x1 - x0, y1 - y0); }

/// Error of the final truth from the route's end (the odom origin is the start).
double finalError(double truth_x, double truth_y, const omni::Waypoint& last) {
  return dist(truth_x, truth_y, kStartX + last.x_m, kStartY + last.y_m);
}

std::vector<omni::Waypoint> oneLeg() {
  std::vector<omni::Waypoint> w(1);
  w[0].x_m = 1.2;
  return w;
}

}  // namespace

TEST(SerialRoute, SquareThroughTheLinkMatchesTheDirectSimulatorWithin1cm) {
  const auto route = paperSquare();
  // Direct simulator, same seed, config and start.
  const auto cfg = omni::sim::loadSimConfig(configDir() + "/robot.yaml", "realistic");
  omni::sim::SimRobot sim(cfg, kSeed);
  sim.resetPose({kStartX, kStartY, 0.0});
  const RouteResult direct = runRoute(sim, route, 90.0);
  ASSERT_TRUE(direct.done);
  const omni::sim::GroundTruth g = sim.groundTruth();
  const double direct_err = finalError(g.pose.x_m, g.pose.y_m, route.back());

  TempDir dir;
  EmulatorProcess emu(emulatorArgs(dir, 5.0));
  RouteResult serial;
  omni::serial::SerialStats st;
  {
    SerialRobot robot(linkOptions(emu.pty(), 5.0));
    serial = runRoute(robot, route, 90.0);
    settle(robot, 0.2);
    st = robot.stats();
  }
  emu.stop();
  ASSERT_TRUE(serial.done);
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  const TruthLine& end = truth.back();
  EXPECT_EQ(end.kind, 'F');
  const double serial_err = finalError(end.x, end.y, route.back());
  std::printf(
      "square: direct final error %.2f cm (%.1f s), serial %.2f cm (%.1f s); finals %.2f cm apart; "
      "samples %lu lost %lu, rtt mean %.2f ms\n",
      100 * direct_err, direct.robot_time_s, 100 * serial_err, serial.robot_time_s,
      100 * dist(g.pose.x_m, g.pose.y_m, end.x, end.y),
      static_cast<unsigned long>(st.samples_received), static_cast<unsigned long>(st.samples_lost),
      1e3 * st.rtt_mean_s);
  EXPECT_LT(std::abs(serial_err - direct_err), 0.01);
  EXPECT_LT(dist(g.pose.x_m, g.pose.y_m, end.x, end.y), 0.01);
  EXPECT_NEAR(serial.robot_time_s, direct.robot_time_s, 1.0);
  EXPECT_EQ(st.samples_lost, 0u);
  EXPECT_FALSE(serial.saw_fault) << serial.fault_message;
  EXPECT_EQ(end.watchdog_trips, 0u);
}

TEST(SerialRoute, SquareCompletesWithOnePercentOfBytesCorrupted) {
  const auto route = paperSquare();
  TempDir dir;
  EmulatorProcess emu(emulatorArgs(dir, 5.0, {"--corrupt", "0.01"}));
  RouteResult r;
  omni::serial::SerialStats st;
  {
    SerialRobot robot(linkOptions(emu.pty(), 5.0));
    r = runRoute(robot, route, 90.0);
    settle(robot, 0.2);
    st = robot.stats();
  }
  emu.stop();
  ASSERT_TRUE(r.done);
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  const double err = finalError(truth.back().x, truth.back().y, route.back());
  std::printf(
      "square, 1%% corrupt: final error %.2f cm; samples %lu, lost %lu (%.1f%%), crc %lu cobs %lu "
      "other %lu\n",
      100 * err, static_cast<unsigned long>(st.samples_received),
      static_cast<unsigned long>(st.samples_lost),
      100.0 * st.samples_lost / (st.samples_received + st.samples_lost),
      static_cast<unsigned long>(st.parser.crc_errors),
      static_cast<unsigned long>(st.parser.cobs_errors),
      static_cast<unsigned long>(st.parser.oversize + st.parser.unknown_type + st.parser.bad_size));
  EXPECT_GT(st.samples_lost, 0u);  // the faults were real
  EXPECT_GT(st.parser.dropped(), 0u);
  EXPECT_LT(err, 0.05);
}

TEST(SerialRoute, TwoSecondSilenceStopsTheRobotReportsTheFaultAndResumes) {
  const auto route = oneLeg();
  const double speed = 2.0;
  TempDir dir;
  // Silence from plant time 3.5 s (1.5 s into the leg, cruising at 0.3 m/s).
  EmulatorProcess emu(emulatorArgs(dir, speed, {"--silence-at", "3.5", "--silence-ms", "2000"}));
  RouteResult r;
  omni::serial::SerialStats st;
  {
    SerialRobot robot(linkOptions(emu.pty(), speed));
    r = runRoute(robot, route, 60.0);
    settle(robot, 0.2);
    st = robot.stats();
    EXPECT_FALSE(robot.status().fault);
  }
  emu.stop();
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(r.saw_fault);
  EXPECT_NE(r.fault_message.find("stale"), std::string::npos) << r.fault_message;
  EXPECT_EQ(st.stale_events, 1u);
  EXPECT_GE(st.samples_lost, 190u);  // ~200 periods of silence
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  // The host stopped the robot: at rest during the last second of the
  // silence, and not by the MCU watchdog (the host's zero set points kept it fed).
  double max_speed = 0.0;
  for (const auto& t : truth)
    if (t.t > 4.5 && t.t < 5.4) max_speed = std::max(max_speed, std::hypot(t.vx, t.vy));
  EXPECT_LT(max_speed, 0.01);
  EXPECT_EQ(truth.back().watchdog_trips, 0u);
  EXPECT_LT(finalError(truth.back().x, truth.back().y, route.back()), 0.03);
}

TEST(SerialRoute, DeviceDisappearsAndReturnsOdometryContinues) {
  const auto route = oneLeg();
  const double speed = 2.0;
  TempDir dir;
  const std::string link = dir.file("ttyOMNI");
  EmulatorProcess emu(
      emulatorArgs(dir, speed, {"--link", link, "--unplug-at", "3.5", "--unplug-ms", "600"}));
  RouteResult r;
  omni::serial::SerialStats st;
  {
    SerialRobot robot(linkOptions(link, speed));
    r = runRoute(robot, route, 60.0);
    settle(robot, 0.2);
    st = robot.stats();
  }
  emu.stop();
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(r.saw_fault);
  EXPECT_EQ(st.device_losses, 1u);
  EXPECT_EQ(st.reconnects, 1u);
  EXPECT_EQ(st.mcu_resets, 0u);
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  // Odometry kept counting through the outage (the MCU's counters did):
  // the estimate agrees with the truth, so the route ended where it should.
  const double est_vs_truth =
      dist(kStartX + r.estimate.x_m, kStartY + r.estimate.y_m, truth.back().x, truth.back().y);
  EXPECT_LT(est_vs_truth, 0.02);
  EXPECT_LT(finalError(truth.back().x, truth.back().y, route.back()), 0.03);
}

TEST(SerialRoute, McuResetMidRouteIsDetectedAndOdometryHasNoJump) {
  const auto route = oneLeg();
  const double speed = 2.0;
  TempDir dir;
  EmulatorProcess emu(emulatorArgs(dir, speed, {"--reset-at", "3.5"}));
  RouteResult r;
  omni::serial::SerialStats st;
  {
    SerialRobot robot(linkOptions(emu.pty(), speed));
    r = runRoute(robot, route, 60.0);
    settle(robot, 0.2);
    st = robot.stats();
  }
  emu.stop();
  EXPECT_TRUE(r.done);
  EXPECT_EQ(st.mcu_resets, 1u);
  const auto truth = readTruth(dir.file("truth.txt"));
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(truth.back().resets, 1u);
  // Counters restarted at 0 on the MCU; without the re-base the estimate
  // would jump by the pre-reset travel (~0.3 m). Only motion between the last
  // pre-reset sample and the boot is lost.
  const double est_vs_truth =
      dist(kStartX + r.estimate.x_m, kStartY + r.estimate.y_m, truth.back().x, truth.back().y);
  EXPECT_LT(est_vs_truth, 0.02);
}
