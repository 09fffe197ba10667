// The run report says what it was measured against: over the serial link
// (no ground truth) the drift rows say so, in text and as JSON null, instead
// of a zero; the heading names the plant and calibration files in use. The
// serial runs go through `omni mcu-emulator` at its default start, where the
// paper's square fits the arena (as `omni run` places it in the simulator).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "omni_calibration/calibration.hpp"
#include "omni_cli/route.hpp"
#include "omni_cli/runner.hpp"
#include "omni_emulator/options.hpp"
#include "omni_host/host_config.hpp"
#include "omni_sim/sim_config.hpp"
#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/pty_process.hpp"
#include "omni_test/temp_dir.hpp"

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kOmni = "OMNI_ROBOT_CONFIG_DIR=" + kConfig + " " + OMNI_CLI_EXE;
const std::string kSquare = kConfig + "/waypoints/square.yaml";

using omni_test::jsonNumber;
using omni_test::q;
using omni_test::shell;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// `text` with every run of spaces as one space (the table's columns aside).
std::string squeezed(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c != ' ' || out.empty() || out.back() != ' ') out += c;
  }
  return out;
}

/// A 20 cm drive along x: a run of a few seconds of robot time.
std::string shortRoute(const omni_test::TempDir& dir) {
  std::string path = dir.file("short.yaml");
  std::ofstream(path) << "name: short\nunits: cm\nwaypoints:\n  - {x: 20, y: 0}\n";
  return path;
}

/// The emulator with the package's robot, at its default start, 5x real time.
omni_test::PtyProcess emulator() {
  setenv("OMNI_ROBOT_CONFIG_DIR", kConfig.c_str(), 1);
  return omni_test::PtyProcess({OMNI_CLI_EXE, "mcu-emulator", "--speed", "5", "--seed", "3"},
                               "omni mcu-emulator");
}

std::string ptyPath(const omni_test::PtyProcess& emu) {
  std::string pty = emu.pty();
  while (!pty.empty() && (pty.back() == '\r' || pty.back() == '\n')) pty.pop_back();
  return pty;
}

}  // namespace

// The emulator's default start is where `omni run` puts the paper's square in
// the simulator: its bounding box 0..1.2 m along x, -1.2..0 m along y centred
// in the 2.4 m arena puts the route's origin at (-0.6, 0.6) m.
TEST(ReportTruth, EmulatorDefaultStartIsTheSquaresPlacement) {
  const omni::sim::EmulatorOptions defaults;
  EXPECT_DOUBLE_EQ(defaults.start_x_m, -0.6);
  EXPECT_DOUBLE_EQ(defaults.start_y_m, 0.6);
  EXPECT_DOUBLE_EQ(defaults.start_yaw_rad, 0.0);
  const omni::sim::SimConfig c = omni::sim::loadSimConfig(kConfig + "/robot.yaml", "ideal");
  const omni::cli::Placement pl =
      omni::cli::placeRoute(omni::cli::loadRoute(kSquare), 0.5 * c.arena.size_x_m,
                            0.5 * c.arena.size_y_m, omni::cli::footprintRadiusM(c));
  EXPECT_NEAR(pl.offset_x_m, defaults.start_x_m, 1e-12);
  EXPECT_NEAR(pl.offset_y_m, defaults.start_y_m, 1e-12);
}

// The README's example: the paper's square over the link, nothing but the
// port given. Every waypoint is reached (exit 0) from the emulator's default
// start; the drift against a truth the host does not have is null, not 0.
TEST(ReportTruth, SerialSquareFromTheDefaultStartHasNoDrift) {
  omni_test::PtyProcess emu = emulator();
  const std::string pty = ptyPath(emu);
  ASSERT_EQ(pty.rfind("/dev/", 0), 0u) << pty;
  std::string out;
  const int rc = shell(kOmni + " run " + kSquare + " --backend serial --port " + q(pty) +
                           " --json --quiet",
                       out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(jsonNumber(out, "waypoints_reached"), 4.0) << out;
  EXPECT_TRUE(has(out, "\"ground_truth\": false")) << out;
  EXPECT_TRUE(has(out, "\"odometry_drift_m\": null")) << out;
  EXPECT_TRUE(has(out, "\"odometry_drift_percent\": null")) << out;
  EXPECT_TRUE(has(out, "\"odometry_drift_heading_deg\": null")) << out;
  EXPECT_TRUE(has(out, "\"other_estimator_drift_m\": null")) << out;
  EXPECT_TRUE(has(out, "\"plant_file\": null")) << out;
  EXPECT_TRUE(has(out, "\"calibration_file\": null")) << out;
  // Against its own estimate the robot is on the path (cm, not the 28 cm of
  // a run into the wall).
  EXPECT_LT(jsonNumber(out, "max_cross_track_error_m"), 0.03) << out;
}

// The text report over the link: no drift figure, the words instead; the
// heading names what it can (no plant off the simulator) and the calibration.
TEST(ReportTruth, SerialTextSaysNoTruthAndNamesTheCalibration) {
  const omni_test::TempDir dir;
  const std::string cal = dir.file("cal.yaml");
  std::ofstream(cal) << omni::host::formatCalibration(omni::host::nominalCalibration(
      omni::host::loadHostConfig(kConfig + "/robot.yaml", kConfig + "/control.yaml")));
  omni_test::PtyProcess emu = emulator();
  std::string out;
  const int rc = shell(kOmni + " run " + q(shortRoute(dir)) + " --backend serial --port " +
                           q(ptyPath(emu)) + " --calibration " + q(cal),
                       out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(has(out, "plant n/a (the robot on the link), calibration " + cal + "\n")) << out;
  EXPECT_TRUE(has(out, "no ground truth on this backend")) << out;
  const std::string rows = squeezed(out);
  EXPECT_TRUE(has(rows, " odometry drift (estimate - truth) no truth - cm\n")) << out;
  EXPECT_TRUE(has(rows, " as % of distance travelled no truth - %\n")) << out;
  EXPECT_TRUE(has(rows, " paper's eq. 13-19 on the same run no truth - cm\n")) << out;
  EXPECT_FALSE(has(out, "nan")) << out;
}

// The simulator's heading: the --plant and --calibration files, or what
// stands in for them; its drift is a number (the truth is there).
TEST(ReportTruth, SimHeadingNamesPlantAndCalibration) {
  const omni_test::TempDir dir;
  const std::string route = shortRoute(dir);
  std::string out;
  ASSERT_EQ(shell(kOmni + " run " + q(route) + " --noise ideal", out), 0) << out;
  EXPECT_TRUE(has(out, "  plant seed-drawn robot, calibration none\n")) << out;
  EXPECT_FALSE(has(out, "no truth")) << out;

  const std::string plant = kConfig + "/robot.yaml";
  const std::string cal = dir.file("cal.yaml");
  std::ofstream(cal) << omni::host::formatCalibration(omni::host::nominalCalibration(
      omni::host::loadHostConfig(plant, kConfig + "/control.yaml")));
  ASSERT_EQ(shell(kOmni + " run " + q(route) + " --noise ideal --plant " + q(plant) +
                      " --calibration " + q(cal) + " --json",
                  out),
            0)
      << out;
  EXPECT_TRUE(has(out, "\"plant_file\": \"" + plant + "\"")) << out;
  EXPECT_TRUE(has(out, "\"calibration_file\": \"" + cal + "\"")) << out;
  EXPECT_TRUE(has(out, "\"ground_truth\": true")) << out;
  EXPECT_GE(jsonNumber(out, "odometry_drift_m"), 0.0) << out;  // a number: NaN fails this
}
