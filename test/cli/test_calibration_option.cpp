// `omni run --calibration FILE`: a bad file is exit 2 naming the file, line
// and key and runs nothing; a nominal file runs exactly as no file; a
// calibration that differs from the plant changes the run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "omni_calibration/calibration.hpp"
#include "omni_host/host_config.hpp"
#include "omni_test/process.hpp"

using namespace omni;

namespace {
const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const std::string kOmni = "OMNI_ROBOT_CONFIG_DIR=" + kConfig + " " + OMNI_CLI_EXE;
const std::string kRoute = kConfig + "/waypoints/drive_forward.yaml";

using omni_test::shell;

std::string write(const std::string& name, const std::string& text) {
  std::string path = testing::TempDir() + "/" + name;
  std::ofstream out(path);
  out << text;
  EXPECT_TRUE(out.good()) << path;
  return path;
}

/// The run's JSON without its wall-clock time (the only field that varies run to run)
/// and the calibration file's name (the heading names the file given, if any).
std::string withoutWallTime(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("wall_time_s") == std::string::npos &&
        line.find("\"calibration_file\"") == std::string::npos)
      out += line + "\n";
  }
  return out;
}

host::HostConfig hostConfig() {
  return host::loadHostConfig(kConfig + "/robot.yaml", kConfig + "/control.yaml");
}
}  // namespace

TEST(RunCalibration, BadFileExitsTwoNamingTheKey) {
  host::Calibration c = host::nominalCalibration(hostConfig());
  c.gyro_z_scale.value = 1.01;
  std::string text = host::formatCalibration(c);
  const std::string from = "gyro_z_scale: {value: 1.01,";
  text.replace(text.find(from), from.size(), "gyro_z_scale: {value: 7,");
  const std::string bad = write("bad_calibration.yaml", text);
  std::string out;
  EXPECT_EQ(shell(kOmni + " run " + kRoute + " --noise ideal --calibration " + bad, out), 2) << out;
  EXPECT_NE(out.find(bad + ":"), std::string::npos) << out;
  EXPECT_NE(out.find("key 'gyro_z_scale.value' = 7: allowed [0.5, 2]"), std::string::npos) << out;
  EXPECT_EQ(out.find("paper-drive-forward"), std::string::npos) << "ran anyway: " << out;

  EXPECT_EQ(shell(kOmni + " run " + kRoute + " --calibration /nonexistent.yaml", out), 2) << out;
  EXPECT_NE(out.find("/nonexistent.yaml"), std::string::npos) << out;
}

TEST(RunCalibration, NominalFileRunsAsNoFileAndAnotherFileChangesTheRun) {
  const host::HostConfig h = hostConfig();
  const std::string nominal =
      write("nominal_calibration.yaml", host::formatCalibration(host::nominalCalibration(h)));
  host::Calibration c = host::nominalCalibration(h);
  c.followers[0].diameter_m.value *= 1.01;  // the host believes a 1 % larger follower
  const std::string larger = write("larger_calibration.yaml", host::formatCalibration(c));
  const std::string run = kOmni + " run " + kRoute + " --noise ideal --json";
  std::string plain, with_nominal, with_larger;
  ASSERT_EQ(shell(run, plain), 0) << plain;
  EXPECT_EQ(shell(run + " --calibration " + nominal, with_nominal), 0) << with_nominal;
  EXPECT_EQ(withoutWallTime(with_nominal), withoutWallTime(plain));
  shell(run + " --calibration " + larger, with_larger);
  EXPECT_NE(withoutWallTime(with_larger), withoutWallTime(plain));
  EXPECT_NE(with_larger.find("paper-drive-forward"), std::string::npos) << with_larger;
}

TEST(EmulatorCalibration, BadFileExitsTwoAndAGoodOneIsPrintedPerParameter) {
  const host::HostConfig h = hostConfig();
  host::Calibration c = host::nominalCalibration(h);
  c.followers[1].diameter_m = {0.05858, 2e-5};
  c.gyro_z_scale = {1.0213, 4e-4};
  const std::string good = write("emulator_calibration.yaml", host::formatCalibration(c));
  std::string text = host::formatCalibration(c);
  const std::string from = "lever_arm_m: {value: 0.2,";
  text.replace(text.find(from), from.size(), "lever_arm_m: {value: 0.3,");
  const std::string bad = write("emulator_bad_calibration.yaml", text);

  std::string out;
  EXPECT_EQ(shell(kOmni + " mcu-emulator --duration 0.1 --calibration " + bad, out), 2) << out;
  EXPECT_NE(out.find(bad + ":"), std::string::npos) << out;
  EXPECT_NE(out.find("key 'followers[0].lever_arm_m.value' = 0.3"), std::string::npos) << out;

  ASSERT_EQ(shell(kOmni + " mcu-emulator --duration 0.1 --calibration " + good, out), 0) << out;
  EXPECT_NE(out.find("followers[1].diameter_m"), std::string::npos) << out;
  EXPECT_NE(out.find("0.05858 +- 2e-05"), std::string::npos) << out;
  EXPECT_NE(out.find("gyro_z_scale"), std::string::npos) << out;
  EXPECT_NE(out.find("1.0213 +- 0.0004"), std::string::npos) << out;
  // The emulated robot's true values beside them: a nominal robot.yaml with
  // the 'ideal' profile has exactly robot.yaml's geometry and gyro scale 1,
  // so the file's 1.0213 +- 0.0004 is (1.0213 - 1) / 0.0004 = 53.25 sigma off.
  ASSERT_EQ(shell(kOmni + " mcu-emulator --duration 0.1 --noise ideal --calibration " + good, out),
            0)
      << out;
  EXPECT_EQ(out.find("true n/a"), std::string::npos) << out;
  EXPECT_NE(out.find("true 1 "), std::string::npos) << out;
  EXPECT_NE(out.find("(est-true)/sigma 53.25"), std::string::npos) << out;
  EXPECT_NE(out.find("/dev/pts/"), std::string::npos) << "emulator did not start: " << out;
}
