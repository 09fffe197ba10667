// End-to-end runs with lowered body-frame limits in control.yaml: a limited
// robot must drive the same line, only slower. The limiter scales (vx, vy,
// wz) by one common factor and the route follower plans each profile within
// the limits (docs/kinematics.md, "Limits keep the direction"); clipping each
// axis on its own bent the 1 m diagonal by 35-42 cm and missed the goal.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/temp_dir.hpp"

namespace {

using omni_test::jsonNumber;
using omni_test::q;
using omni_test::readAll;
using omni_test::shell;

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kData = OMNI_TEST_DATA_DIR;
const std::string kOmni =
    std::string("OMNI_ROBOT_CONFIG_DIR=") + OMNI_TEST_CONFIG_DIR + " " + OMNI_CLI_EXE;

/// config/control.yaml with `limits.<key>` set to `value`, written into `dir`.
std::string controlWith(const omni_test::TempDir& dir, const std::string& key,
                        const std::string& value) {
  const std::string text = readAll(kConfig + "/control.yaml");
  // The value after "\n  key: " (the limits section is the one indenting these keys).
  const std::regex number("\\n  " + key + ": ([^ #\\n]+)");
  std::smatch m;
  if (!std::regex_search(text, m, number)) {
    ADD_FAILURE() << key << " not in control.yaml";
    return "";
  }
  std::string path = dir.file("control.yaml");
  std::ofstream(path) << text.substr(0, m.position(1)) << value
                      << text.substr(m.position(1) + m.length(1));
  return path;
}

struct Outcome {
  bool reached = false;
  double max_cross_track_m = 0.0;
  double final_position_m = 0.0;
  double sim_time_s = 0.0;
};

Outcome run(const std::string& route, const std::string& control, const std::string& extra = "") {
  std::string out;
  const int rc = shell(kOmni + " run " + q(kData + "/" + route) + " --control " + q(control) +
                           " --json --quiet " + extra,
                       out);
  EXPECT_EQ(rc, 0) << out;
  Outcome o;
  o.reached = out.find("\"reached\": true") != std::string::npos;
  o.max_cross_track_m = jsonNumber(out, "max_cross_track_error_m");
  o.final_position_m = jsonNumber(out, "final_position_error_m");
  o.sim_time_s = jsonNumber(out, "sim_time_s");
  return o;
}

void expectOnTheLine(const Outcome& o) {
  EXPECT_TRUE(o.reached);
  EXPECT_LE(o.max_cross_track_m, 0.01);
  EXPECT_LE(o.final_position_m, 0.01);
}

}  // namespace

// max_vx a tenth of 0.8: the profile cruises at 0.8 * 0.08 / cos 45 deg =
// 0.0905 m/s along the line (waypoint_follower.hpp, kProfileLimitMargin), so
// the 1.41 m take 15.8 s instead of 5.3 s; on the line all the way.
TEST(LimitedRuns, LowSpeedLimitOnOneAxisKeepsTheDiagonal) {
  const omni_test::TempDir dir("omni_limited");
  const Outcome o = run("diagonal_1m.yaml", controlWith(dir, "max_vx_m_s", "0.08"));
  expectOnTheLine(o);
  EXPECT_GT(o.sim_time_s, 1.414 / 0.0906);  // slower, as planned
}

// max_ax 0.15 (a tenth of 1.5): the profile accelerates at 0.8 * 0.15 / cos 45
// deg = 0.17 m/s^2 instead of 0.5.
TEST(LimitedRuns, LowAccelerationLimitKeepsTheDiagonal) {
  const omni_test::TempDir dir("omni_limited");
  expectOnTheLine(run("diagonal_1m.yaml", controlWith(dir, "max_ax_m_s2", "0.15")));
}

// max_wz a tenth of 3.0 on the diagonal that turns 90 deg on the way: the turn
// is planned at 0.8 * 0.3 = 0.24 rad/s. On `ideal` (the realistic profile's
// uncalibrated gyro scale error spreads a turning run's translation by ~1.5 cm
// even with the default limits, test_runs.cpp).
TEST(LimitedRuns, LowYawRateLimitKeepsTheTurningDiagonal) {
  const omni_test::TempDir dir("omni_limited");
  expectOnTheLine(
      run("diagonal_1m_turning.yaml", controlWith(dir, "max_wz_rad_s", "0.3"), "--noise ideal"));
}
