// Processor in the loop: `omni mcu-emulator --firmware omni_firmware_pil.elf`
// boots the real ARM image in QEMU with the Bullet plant on its USART2 plant
// link (docs/firmware.md, "Processor in the loop"). The paper's square over
// `omni run --backend serial`, against the plant's ground truth and against
// the SITL emulator on the same seed; the image's watchdog stopping the
// plant. Times are the MCU's/plant's (QEMU may run well below real time on
// this shared machine); host-time bounds are only generous time-outs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "omni_emulator/options.hpp"
#include "omni_protocol/faults.hpp"
#include "omni_protocol/protocol.hpp"
#include "omni_serial/serial_robot.hpp"
#include "omni_test/emulator_process.hpp"
#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"
#include "omni_test/temp_dir.hpp"

using namespace omni_test;

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kSquare = kConfig + "/waypoints/square.yaml";
const std::string kElf = OMNI_FIRMWARE_PIL_ELF;

bool haveQemu() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && access((d + "/qemu-system-arm").c_str(), X_OK) == 0) return true;
  return false;
}

#define SKIP_WITHOUT_QEMU()                                            \
  if (!haveQemu()) GTEST_SKIP() << "qemu-system-arm is not installed " \
                                   "(scripts/debian-packages.txt)"

/// `omni mcu-emulator` (SITL, or PIL with --firmware) with the package's robot.
PtyProcess omniEmulator(std::vector<std::string> args) {
  setenv("OMNI_ROBOT_CONFIG_DIR", kConfig.c_str(), 1);
  args.insert(args.begin(), {OMNI_CLI_EXE, "mcu-emulator"});
  return PtyProcess(args, "omni mcu-emulator", 60.0);
}

/// The square over the serial backend on `pty`: its JSON report.
std::string runSquare(const std::string& pty, int& rc) {
  std::string out;
  rc = shell("OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " + q(OMNI_CLI_EXE) + " run " + q(kSquare) +
                 " --backend serial --port " + q(pty) + " --json --quiet",
             out);
  return out;
}

/// Position at plant time t, linear between the 10 Hz truth lines.
void at(const std::vector<TruthLine>& tr, double t, double& x, double& y) {
  auto it = std::lower_bound(tr.begin(), tr.end(), t,
                             [](const TruthLine& l, double v) { return l.t < v; });
  if (it == tr.begin() || it == tr.end()) {
    const TruthLine& l = it == tr.end() ? tr.back() : tr.front();
    x = l.x;
    y = l.y;
    return;
  }
  const TruthLine& b = *it;
  const TruthLine& a = *(it - 1);
  const double u = (t - a.t) / (b.t - a.t);
  x = a.x + u * (b.x - a.x);
  y = a.y + u * (b.y - a.y);
}

/// Plant time the robot first moved 2 mm from where it stood.
double motionStart(const std::vector<TruthLine>& tr) {
  for (const TruthLine& l : tr)
    if (std::hypot(l.x - tr.front().x, l.y - tr.front().y) > 0.002) return l.t;
  return tr.back().t;
}

/// The largest distance between the two trajectories at every second of
/// `a` after its start of motion, `b` shifted in time by `offset_s`.
double maxGapM(const std::vector<TruthLine>& a, const std::vector<TruthLine>& b, double offset_s) {
  double gap = 0.0;
  const double t0 = motionStart(a);
  for (int k = 0;; ++k) {
    const double t = t0 + k;
    if (t >= a.back().t || t + offset_s >= b.back().t) break;
    double xa, ya, xb, yb;
    at(a, t, xa, ya);
    at(b, t + offset_s, xb, yb);
    gap = std::max(gap, std::hypot(xa - xb, ya - yb));
  }
  return gap;
}

/// Drives all four wheels at 5 rad/s on an emulator whose wheel 1 is miswired
/// (`--miswire KIND:1`) and checks the runaway detector: the fault latched for
/// wheel 1 in FAULTS with PLANT_FAULT, every wheel cut to rest while the host
/// keeps commanding, the plant's truth standing still. Returns the MCU time
/// from the first set point to the latch [s].
double runawayLatchS(std::vector<std::string> emulator_args, const std::string& truth_file) {
  emulator_args.insert(emulator_args.end(), {"--truth-out", truth_file});
  PtyProcess emu = omniEmulator(emulator_args);
  omni::serial::SerialOptions o;
  o.port = emu.pty();
  o.connect_timeout_s = 20.0;
  o.stale_timeout_s = 5.0;  // QEMU may stall on a busy machine: no host-side stop here
  omni::serial::SerialRobot robot(o);
  omni::SensorSample s;
  robot.setWheelSpeeds({5, 5, 5, 5});
  EXPECT_TRUE(robot.waitForSample(s, 10.0));
  const double start_s = s.stamp_s;
  double latched_s = -1.0;
  while (s.stamp_s < start_s + 1.5) {
    robot.setWheelSpeeds({5, 5, 5, 5});  // the host keeps asking: the MCU must not obey
    if (!robot.waitForSample(s, 10.0)) break;
    const std::uint32_t bit = omni::protocol::runawayFaultBit(0);
    if (latched_s < 0.0 && (robot.status().mcu_faults & bit) != 0) latched_s = s.stamp_s - start_s;
  }
  EXPECT_GE(latched_s, 0.0) << "no runaway_wheel_1 in FAULTS";
  EXPECT_TRUE(robot.stats().mcu_flags & omni::protocol::kFlagPlantFault);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.wheel_speed_rad_s[i], 0.0, 0.2) << "wheel " << i + 1;
  const auto truth = readTruth(truth_file);
  EXPECT_FALSE(truth.empty());
  if (!truth.empty()) {
    EXPECT_LT(std::abs(truth.back().wz), 0.05);
    EXPECT_LT(std::hypot(truth.back().vx, truth.back().vy), 0.01);
  }
  return latched_s;
}

}  // namespace

// The paper's square on the real image: every waypoint reached, back within
// 2 cm of its start in the plant's truth, and the same seed through the SITL
// emulator drives the same trajectory (within 1 cm at every second, once the
// two runs' start times, which depend on when `omni run` connected, are
// aligned to the millisecond that fits best, searched +-0.3 s around the
// starts of motion).
TEST(Pil, SquareReachesEveryWaypointAndAgreesWithSitl) {
  SKIP_WITHOUT_QEMU();
  TempDir dir;
  std::vector<TruthLine> pil, sitl;
  {
    PtyProcess emu = omniEmulator({"--firmware", kElf, "--truth-out", dir.file("pil.txt")});
    int rc = -1;
    const std::string out = runSquare(emu.pty(), rc);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_EQ(jsonNumber(out, "waypoints_reached"), 4.0) << out;
    // The image kept every 1 ms tick through the run (FAULTS tick_overruns).
    std::string probe;
    shell(q(OMNI_CLI_EXE) + " probe --json --seconds 0.5 --port " + q(emu.pty()), probe);
    EXPECT_EQ(jsonNumber(probe, "tick_overruns"), 0.0) << probe;
    EXPECT_EQ(emu.stop(), 143);
    pil = readTruth(dir.file("pil.txt"));
  }
  ASSERT_GE(pil.size(), 100u);
  ASSERT_EQ(pil.back().kind, 'F');
  const omni::sim::EmulatorOptions defaults;
  EXPECT_LT(std::hypot(pil.back().x - defaults.start_x_m, pil.back().y - defaults.start_y_m), 0.02);
  // It went round the square (1.2 m sides), not nowhere.
  double max_x = -1e9;
  for (const TruthLine& l : pil) max_x = std::max(max_x, l.x);
  EXPECT_GT(max_x - defaults.start_x_m, 1.1);
  {
    PtyProcess emu = omniEmulator({"--speed", "5", "--truth-out", dir.file("sitl.txt")});
    int rc = -1;
    const std::string out = runSquare(emu.pty(), rc);
    ASSERT_EQ(rc, 0) << out;
    emu.stop();
    sitl = readTruth(dir.file("sitl.txt"));
  }
  ASSERT_GE(sitl.size(), 100u);
  const double base = motionStart(sitl) - motionStart(pil);
  double best = 1e9;
  for (int k = -300; k <= 300; ++k) best = std::min(best, maxGapM(pil, sitl, base + k * 1e-3));
  EXPECT_LT(best, 0.01) << "PIL and SITL trajectories differ by " << best << " m";
}

// The image's motor watchdog (500 ms) stops the plant: wheels turning 0.4 s
// after the last set point, stopped (and WATCHDOG_STOP) 0.6 s after it, and
// in the plant's truth the robot spinning at 0.3 s and standing from 0.8 s.
TEST(Pil, WatchdogStopsThePlantHalfASecondAfterTheLastSetPoint) {
  SKIP_WITHOUT_QEMU();
  TempDir dir;
  PtyProcess emu = omniEmulator({"--firmware", kElf, "--truth-out", dir.file("truth.txt")});
  omni::serial::SerialOptions o;
  o.port = emu.pty();
  o.connect_timeout_s = 20.0;
  o.stale_timeout_s = 5.0;  // QEMU may stall on a busy machine: no host-side stop here
  omni::serial::SerialRobot robot(o);
  omni::SensorSample s;
  for (int i = 0; i < 60; ++i) {
    robot.setWheelSpeeds({5, 5, 5, 5});
    ASSERT_TRUE(robot.waitForSample(s, 10.0));
  }
  const double last_setpoint_s = s.stamp_s;
  EXPECT_GT(std::abs(s.wheel_speed_rad_s[0]), 3.0);
  while (s.stamp_s < last_setpoint_s + 0.4) ASSERT_TRUE(robot.waitForSample(s, 10.0));
  EXPECT_GT(std::abs(s.wheel_speed_rad_s[0]), 3.0) << "stopped before the watchdog's 0.5 s";
  EXPECT_FALSE(robot.stats().mcu_flags & omni::protocol::kFlagWatchdogStop);
  while (s.stamp_s < last_setpoint_s + 0.6) ASSERT_TRUE(robot.waitForSample(s, 10.0));
  EXPECT_NEAR(s.wheel_speed_rad_s[0], 0.0, 0.2);
  EXPECT_TRUE(robot.stats().mcu_flags & omni::protocol::kFlagWatchdogStop);
  // The plant's truth, on the same clock (plant time = MCU ticks + the boot
  // tick): spinning 0.3 s after the last set point, standing from 0.8 s.
  while (s.stamp_s < last_setpoint_s + 0.95) ASSERT_TRUE(robot.waitForSample(s, 10.0));
  const auto truth = readTruth(dir.file("truth.txt"));
  int spinning = 0, standing = 0;
  for (const TruthLine& l : truth) {
    if (std::abs(l.t - (last_setpoint_s + 0.3)) < 0.051) {
      EXPECT_GT(std::abs(l.wz), 0.5) << "t " << l.t;
      ++spinning;
    }
    if (l.t >= last_setpoint_s + 0.8) {
      EXPECT_LT(std::abs(l.wz), 0.05) << "t " << l.t;
      EXPECT_LT(std::hypot(l.vx, l.vy), 0.01) << "t " << l.t;
      ++standing;
    }
  }
  EXPECT_GE(spinning, 1);
  EXPECT_GE(standing, 1);
}

TEST(Pil, OptionsThatCannotApplyAreRefusedWithTheReason) {
  setenv("OMNI_ROBOT_CONFIG_DIR", kConfig.c_str(), 1);
  std::string out;
  const int rc = shell(q(OMNI_CLI_EXE) + " mcu-emulator --firmware " + q(kElf) +
                           " --drop 0.1 --reset-at 1 --duration 0.1",
                       out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--drop, --reset-at cannot apply: the host link is QEMU's USART1"),
            std::string::npos)
      << out;
  EXPECT_EQ(
      shell(q(OMNI_CLI_EXE) + " mcu-emulator --firmware /nonexistent.elf --duration 0.1", out), 2);
  EXPECT_NE(out.find("/nonexistent.elf: no such image"), std::string::npos) << out;
}

// The runaway detector on a miswired wheel: in SITL for both faults, on the
// real image for a motor wired backwards. The latch comes 50 ms after the
// wheel leaves its envelope (docs/firmware.md, "Runaway detector"); FAULTS
// goes out with the next TELEMETRY (10 ms): the host knows within 0.2 s of
// its first set point (measured 0.06-0.07 s).
TEST(Pil, RunawayDetectorCutsAMiswiredWheelInSitlAndOnTheImage) {
  TempDir dir;
  for (const char* kind : {"encoder:1", "motor:1"}) {
    SCOPED_TRACE(std::string("SITL --miswire ") + kind);
    const double latched_s = runawayLatchS({"--miswire", kind}, dir.file("sitl.txt"));
    std::printf("[ figures ] SITL %s: runaway_wheel_1 at the host %.3f s after the first set point\n",
                kind, latched_s);
    EXPECT_LT(latched_s, 0.2);
  }
  SKIP_WITHOUT_QEMU();
  SCOPED_TRACE("PIL --miswire motor:1");
  const double latched_s =
      runawayLatchS({"--firmware", kElf, "--miswire", "motor:1"}, dir.file("pil.txt"));
  std::printf("[ figures ] PIL motor:1: runaway_wheel_1 at the host %.3f s after the first set point\n",
              latched_s);
  EXPECT_LT(latched_s, 0.2);
}
