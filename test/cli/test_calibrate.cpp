// `omni calibrate` end to end on the simulator: the file is written, its
// figures are reported, measurements come from the ground truth, a file or a
// person at a terminal (a pseudo-terminal here), and bad input is refused by
// name before the robot moves.
#include <gtest/gtest.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

using omni_test::jsonNumber;
using omni_test::q;
using omni_test::readAll;

/// Runs `omni calibrate ARGS`; stdout and stderr to `output`; the exit code.
int calibrate(const std::string& args, std::string& output) {
  return omni_test::shell("OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " + q(OMNI_CLI_EXE) +
                              " calibrate " + args + " < /dev/null",
                          output);
}

std::string freshDir(const std::string& tag) {
  std::string d = testing::TempDir() + "/omni_calibrate_" + tag;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const char* const kLegs[] = {"+x run",
                             "-x run",
                             "+x run",
                             "-x run",
                             "+x run",
                             "-x run",
                             "+y run",
                             "-y run",
                             "+y run",
                             "-y run",
                             "+y run",
                             "-y run",
                             "spin CCW",
                             "spin CCW",
                             "spin CW",
                             "spin CW",
                             "spin CCW",
                             "spin CW",
                             "counter-clockwise square",
                             "clockwise square",
                             "counter-clockwise square",
                             "clockwise square"};
constexpr int kMeasurements = sizeof(kLegs) / sizeof(kLegs[0]);

std::string measurementsFile(int count, const std::string& first_leg) {
  std::ostringstream s;
  s << "points:\n";
  for (int i = 0; i < count; ++i) {
    s << "  - {leg: \"" << (i == 0 ? first_leg : kLegs[i]) << "\", dx_mm: 0.5, dy_mm: -0.5, "
      << "dyaw_deg: 0.02}\n";
  }
  return s.str();
}

}  // namespace

TEST(Calibrate, SimulatorRunWritesTheFileAndReportsUmbmark) {
  const std::string dir = freshDir("sim");
  std::string out;
  ASSERT_EQ(calibrate("--out " + q(dir + "/cal.yaml") + " --seed 21 --json", out), 0) << out;
  EXPECT_TRUE(fs::exists(dir + "/cal.yaml"));
  EXPECT_LE(jsonNumber(out, "routine_s"), 180.0) << out;
  EXPECT_GT(jsonNumber(out, "routine_s"), 60.0) << out;
  EXPECT_GT(jsonNumber(out, "umbmark_before_m"), 0.0) << out;
  EXPECT_LT(jsonNumber(out, "umbmark_after_m"), 0.02) << out;
  EXPECT_NE(out.find("\"name\": \"gyro_z_scale\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"name\": \"followers[2].lever_arm_m\""), std::string::npos) << out;
}

TEST(Calibrate, BadInputIsRefusedByNameBeforeTheRobotMoves) {
  const std::string dir = freshDir("bad");
  std::string out;
  EXPECT_EQ(calibrate("--seed 1", out), 2);
  EXPECT_NE(out.find("--out FILE is required"), std::string::npos) << out;
  EXPECT_EQ(calibrate("--out " + q(dir + "/c.yaml") + " --backend serial", out), 2);
  EXPECT_NE(out.find("needs --port"), std::string::npos) << out;
  EXPECT_EQ(
      calibrate("--out " + q(dir + "/c.yaml") + " --backend serial --port /dev/null --plant x",
                out),
      2);
  EXPECT_NE(out.find("--plant"), std::string::npos) << out;
  EXPECT_EQ(calibrate("--out " + q(dir + "/c.yaml") + " --side 0.1", out), 2);
  EXPECT_NE(out.find("side_m"), std::string::npos) << out;
  EXPECT_EQ(calibrate("--out " + q(dir + "/no/such/dir/c.yaml"), out), 1);
  EXPECT_NE(out.find("no/such/dir"), std::string::npos) << out;

  std::ofstream(dir + "/short.yaml") << measurementsFile(kMeasurements - 1, kLegs[0]);
  EXPECT_EQ(
      calibrate("--out " + q(dir + "/c.yaml") + " --measurements " + q(dir + "/short.yaml"), out),
      2);
  EXPECT_NE(out.find("points"), std::string::npos) << out;
  EXPECT_NE(out.find("short.yaml"), std::string::npos) << out;
  std::ofstream(dir + "/other.yaml") << measurementsFile(kMeasurements, "spin CCW");
  EXPECT_EQ(
      calibrate("--out " + q(dir + "/c.yaml") + " --measurements " + q(dir + "/other.yaml"), out),
      2);
  EXPECT_NE(out.find("points[0].leg"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/c.yaml"));
}

// The same offsets from a file give the same calibration file twice
// (repeatable), apart from its date line.
TEST(Calibrate, MeasurementsFileIsRepeatable) {
  const std::string dir = freshDir("file");
  std::ofstream(dir + "/m.yaml") << measurementsFile(kMeasurements, kLegs[0]);
  std::string out;
  for (const char* name : {"a.yaml", "b.yaml"}) {
    ASSERT_EQ(calibrate("--out " + q(dir + "/" + name) + " --measurements " + q(dir + "/m.yaml") +
                            " --seed 4",
                        out),
              0)
        << out;
  }
  auto body = [](const std::string& text) {
    std::string kept;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (line.find("created") == std::string::npos) kept += line + "\n";
    }
    return kept;
  };
  EXPECT_EQ(body(readAll(dir + "/a.yaml")), body(readAll(dir + "/b.yaml")));
  EXPECT_NE(readAll(dir + "/a.yaml").find(dir + "/m.yaml"), std::string::npos);
}

// A person at a terminal: every prompt says which leg, where the floor mark
// is, what to measure, in which direction and unit; a bad answer is asked
// again; the file is written after the last answer.
TEST(Calibrate, AsksAPersonAtATerminal) {
  const std::string dir = freshDir("pty");
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setenv("OMNI_ROBOT_CONFIG_DIR", kConfig.c_str(), 1);
    const std::string out = dir + "/cal.yaml";
    execl(OMNI_CLI_EXE, OMNI_CLI_EXE, "calibrate", "--ask", "--seed", "2", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string seen;
  std::size_t answered_at = 0;
  int answers = 0;
  bool said_bad = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{master, POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    char buf[4096];
    const ssize_t n = read(master, buf, sizeof buf);
    if (n <= 0) break;  // the child closed the terminal
    seen.append(buf, static_cast<std::size_t>(n));
    const std::size_t prompt = seen.find("]: ", answered_at);
    if (prompt == std::string::npos) continue;
    answered_at = prompt + 3;
    std::string answer = "0\n";
    if (!said_bad) {
      answer = "three\n";  // not a number: asked again
      said_bad = true;
    } else {
      ++answers;
    }
    ASSERT_EQ(write(master, answer.data(), answer.size()), static_cast<ssize_t>(answer.size()));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  close(master);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << seen.substr(seen.size() > 3000 ? seen.size() - 3000 : 0);
  EXPECT_EQ(answers, 3 * kMeasurements);
  EXPECT_NE(seen.find("Measurement 1 of " + std::to_string(kMeasurements) + ", after '+x run'"),
            std::string::npos);
  EXPECT_NE(seen.find("offset along x [mm, + = forward of the mark]"), std::string::npos);
  EXPECT_NE(seen.find("heading offset [deg, + = turned counter-clockwise]"), std::string::npos);
  EXPECT_NE(seen.find("expected a number"), std::string::npos);
  EXPECT_NE(seen.find("y 1.000 m"), std::string::npos);  // the +y run's mark
  EXPECT_TRUE(fs::exists(dir + "/cal.yaml"));
}

// A plant whose followers and gyro differ from robot.yaml (follower 1 1.2 %
// larger, follower 2 turned 0.8 deg, follower 3 2.5 mm further out, and the
// seed's datasheet IMU terms): uncalibrated, the centred turn misses issue
// 11's heading target; calibrated on the same robot it meets the targets.
TEST(Calibrate, CalibratedRunMeetsTheTargetsOnAPerturbedPlant) {
  const std::string dir = freshDir("plant");
  std::string robot = readAll(kConfig + "/robot.yaml");
  auto replace = [&robot](const std::string& from, const std::string& to) {
    const auto p = robot.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    robot.replace(p, from.size(), to);
  };
  replace("wheel_diameter_m: 0.058     # nominal", "wheel_diameter_m: 0.058696  # +1.2 %");
  replace("rolling_direction: [0.0, 1.0]", "rolling_direction: [-0.0139622, 0.9999025]");
  replace("position_m: [-0.2, 0.0]", "position_m: [-0.2025, 0.0]");
  std::ofstream(dir + "/plant.yaml") << robot;
  std::ofstream(dir + "/turn.yaml") << readAll(kConfig + "/waypoints/centered_turn.yaml");
  const std::string plant = " --plant " + q(dir + "/plant.yaml") + " --seed 4";
  std::string out;
  ASSERT_EQ(calibrate("--out " + q(dir + "/cal.yaml") + plant, out), 0) << out;

  auto run = [&](const std::string& extra) {
    const omni_test::CommandResult r =
        omni_test::run("OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " + q(OMNI_CLI_EXE) + " run " +
                       q(dir + "/turn.yaml") + plant + extra + " --json");
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.output;
    return r.output;
  };
  const std::string before = run("");
  const std::string after = run(" --calibration " + q(dir + "/cal.yaml"));
  EXPECT_GT(jsonNumber(before, "final_heading_error_deg"), 0.5) << before;
  EXPECT_LE(jsonNumber(after, "final_heading_error_deg"), 0.3) << after;
  EXPECT_LE(jsonNumber(after, "max_cross_track_error_m"), 0.01) << after;
  EXPECT_LT(jsonNumber(after, "odometry_drift_percent"),
            0.5 * jsonNumber(before, "odometry_drift_percent"))
      << before << after;
}

// The serial path: the routine through the link to the microcontroller
// emulator (started 0.5 m behind and right of the arena centre, so the
// routine's 1 m square fits), the offsets from a file as a person would have
// typed them. The routine takes the same robot time as in the simulator.
TEST(Calibrate, SerialBackendThroughTheEmulator) {
  const std::string dir = freshDir("serial");
  std::ofstream(dir + "/m.yaml") << measurementsFile(kMeasurements, kLegs[0]);
  // 215 s of emulated time at 5x (the routine and the validation take 186 s):
  // the emulator ends by itself after the run.
  setenv("OMNI_ROBOT_CONFIG_DIR", kConfig.c_str(), 1);  // the emulator's robot
  omni_test::PtyProcess emu(
      {OMNI_CLI_EXE, "mcu-emulator", "--speed", "5", "--start=-0.5,-0.5", "--duration", "215"},
      "omni mcu-emulator");
  std::string pty = emu.pty();
  while (!pty.empty() && pty.back() == '\r') pty.pop_back();
  ASSERT_EQ(pty.rfind("/dev/pts/", 0), 0u) << pty;
  std::string out;
  const int rc = calibrate("--backend serial --port " + q(pty) + " --measurements " +
                               q(dir + "/m.yaml") + " --out " + q(dir + "/cal.yaml") + " --json",
                           out);
  emu.stop();
  ASSERT_EQ(rc, 0) << out;
  EXPECT_LE(jsonNumber(out, "routine_s"), 180.0) << out;
  EXPECT_GT(jsonNumber(out, "routine_s"), 100.0) << out;
  const std::string file = readAll(dir + "/cal.yaml");
  EXPECT_NE(file.find("backend: \"serial\""), std::string::npos) << file;
  EXPECT_NE(file.find(dir + "/m.yaml"), std::string::npos) << file;
}
