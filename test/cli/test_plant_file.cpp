// `omni plant`: one simulated robot in a file (docs/simulator.md, "The plant
// file"), fed to omni run, omni calibrate, omni mcu-emulator and the host's
// backend. The seed then draws only the run's noise.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "omni_host/backend.hpp"
#include "omni_test/json.hpp"
#include "omni_test/process.hpp"
#include "omni_test/temp_dir.hpp"

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;

using omni_test::q;
using omni_test::readAll;
using omni_test::shell;

int omni(const std::string& args, std::string& output) {
  return shell(
      "OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " + q(OMNI_CLI_EXE) + " " + args + " < /dev/null",
      output);
}

/// `omni plant --seed SEED ARGS --out DIR/NAME`: the file's path.
std::string makePlant(const omni_test::TempDir& dir, const std::string& name,
                      const std::string& args) {
  std::string path = dir.file(name);
  std::string out;
  EXPECT_EQ(omni("plant " + args + " --out " + q(path), out), 0) << out;
  EXPECT_NE(out.find("wrote " + path), std::string::npos) << out;
  return path;
}

/// The report without its wall-clock figure and the plant file's name (the
/// two lines a run with the plant file may differ in).
std::string withoutWallTime(std::string json) {
  for (const char* key : {"  \"wall_time_s\":", "  \"plant_file\":"}) {
    const auto at = json.find(key);
    EXPECT_NE(at, std::string::npos) << json;
    if (at != std::string::npos) json.erase(at, json.find('\n', at) + 1 - at);
  }
  return json;
}

double jsonValue(const std::string& json, const std::string& key) {
  const double v = omni_test::jsonNumber(json, key);
  EXPECT_FALSE(std::isnan(v)) << key << " in " << json;
  return v;
}

/// The sensor truth the host's simulated backend reports for this plant and seed.
omni::host::SimSensorTruth truthOf(const std::string& plant, std::uint64_t seed) {
  omni::host::BackendOptions o;
  o.robot_yaml = kConfig + "/robot.yaml";
  o.plant_yaml = plant;
  o.seed = seed;
  return omni::host::openBackend(o).sim->sensorTruth();
}

// The property the file exists for: a run with the file of seed S and seed S
// is the run with seed S alone, every figure of the report bit for bit but
// the wall time (the
// robot's draws are a random stream of their own). The file says what made it.
TEST(PlantFile, RunWithThePlantOfItsSeedIsTheSeedDrawnRun) {
  const omni_test::TempDir dir("omni_plant_run");
  const std::string plant = makePlant(dir, "p5.yaml", "--seed 5");
  const std::string text = readAll(plant);
  EXPECT_NE(text.find("omni plant --seed 5 --noise realistic"), std::string::npos) << text;
  EXPECT_NE(text.find("\ndrawn:"), std::string::npos) << text;
  const std::string route = q(kConfig + "/waypoints/drive_forward.yaml");
  std::string alone, with_file, other_seed;
  ASSERT_EQ(omni("run " + route + " --seed 5 --json --quiet", alone), 0) << alone;
  ASSERT_EQ(omni("run " + route + " --seed 5 --json --quiet --plant " + q(plant), with_file), 0)
      << with_file;
  EXPECT_EQ(withoutWallTime(alone), withoutWallTime(with_file));
  ASSERT_EQ(omni("run " + route + " --seed 6 --json --quiet --plant " + q(plant), other_seed), 0);
  EXPECT_NE(jsonValue(other_seed, "final_heading_error_deg"),
            jsonValue(alone, "final_heading_error_deg"));
}

// The same file with two seeds is the same robot: the backend reports the
// file's terms whatever the seed; without the file the seed draws them.
TEST(PlantFile, SameRobotWhateverTheSeed) {
  const omni_test::TempDir dir("omni_plant_truth");
  const std::string plant = makePlant(dir, "p11.yaml", "--seed 11");
  const omni::host::SimSensorTruth a = truthOf(plant, 11), b = truthOf(plant, 12);
  const omni::host::SimSensorTruth drawn11 = truthOf("", 11), drawn12 = truthOf("", 12);
  EXPECT_EQ(a.gyro_matrix, b.gyro_matrix);
  EXPECT_EQ(a.gyro_bias_initial_rad_s, b.gyro_bias_initial_rad_s);
  EXPECT_EQ(a.accel_matrix, b.accel_matrix);
  for (std::size_t k = 0; k < a.followers.size(); ++k) {
    EXPECT_EQ(a.followers[k].diameter_m, b.followers[k].diameter_m) << k;
    EXPECT_EQ(a.followers[k].position_m, b.followers[k].position_m) << k;
    EXPECT_EQ(a.followers[k].rolling_direction, b.followers[k].rolling_direction) << k;
  }
  EXPECT_EQ(a.gyro_matrix, drawn11.gyro_matrix);  // seed 11's robot
  EXPECT_EQ(a.followers[0].diameter_m, drawn11.followers[0].diameter_m);
  EXPECT_NE(drawn12.gyro_matrix, drawn11.gyro_matrix);
  EXPECT_NE(drawn12.followers[0].diameter_m, drawn11.followers[0].diameter_m);
}

// Calibrated on one seed, driven on another: the same plant file is the same
// robot, so the calibration holds (the centred turn's heading). Without the
// file the two seeds are two robots and the turn ends ~1.4 deg off
// (docs/calibration.md, "Quick start"). The routine is 185 s simulated.
TEST(PlantFile, CalibrationOnOneSeedHoldsOnAnotherWithTheSamePlant) {
  const omni_test::TempDir dir("omni_plant_cal");
  const std::string plant = makePlant(dir, "p.yaml", "--seed 11");
  const std::string cal = dir.file("cal.yaml");
  std::string out;
  ASSERT_EQ(omni("calibrate --plant " + q(plant) + " --seed 11 --out " + q(cal) + " --json", out),
            0)
      << out;
  const std::string turn = q(kConfig + "/waypoints/centered_turn.yaml");
  ASSERT_EQ(omni("run " + turn + " --plant " + q(plant) + " --seed 12 --calibration " + q(cal) +
                     " --json --quiet",
                 out),
            0)
      << out;
  const double heading_deg = jsonValue(out, "final_heading_error_deg");
  std::printf("centred turn, calibrated on seed 11, run on seed 12, same plant: %.3f deg\n",
              heading_deg);
  EXPECT_LE(std::abs(heading_deg), 0.3) << out;
}

TEST(PlantFile, EveryFrontEndTakesThePlantFile) {
  const omni_test::TempDir dir("omni_plant_emu");
  const std::string plant = makePlant(dir, "p.yaml", "--seed 3 --noise paper-like");
  EXPECT_NE(readAll(plant).find("--noise paper-like"), std::string::npos);
  std::string out;
  EXPECT_EQ(omni("mcu-emulator --plant " + q(plant) + " --duration 0.2 --speed 20", out), 0) << out;
  EXPECT_NE(out.find("/dev/pts/"), std::string::npos) << out;
  // The drawn terms of paper-like reach the host's backend.
  const omni::host::SimSensorTruth t = truthOf(plant, 99);
  omni::host::BackendOptions o;
  o.robot_yaml = kConfig + "/robot.yaml";
  o.noise = "paper-like";
  o.seed = 3;
  const omni::host::SimSensorTruth drawn = omni::host::openBackend(o).sim->sensorTruth();
  EXPECT_EQ(t.gyro_matrix, drawn.gyro_matrix);
  EXPECT_EQ(t.followers[2].effective_diameter_m, drawn.followers[2].effective_diameter_m);
}

namespace {

/// `text` with every number replaced by '#', the numbers in `numbers`.
std::string numbersOut(const std::string& text, std::vector<double>& numbers) {
  auto digit = [&](std::size_t i) {
    return i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])) != 0;
  };
  std::string rest;
  for (std::size_t i = 0; i < text.size();) {
    if (digit(i) || ((text[i] == '-' || text[i] == '+') && digit(i + 1))) {
      char* end = nullptr;
      numbers.push_back(std::strtod(text.c_str() + i, &end));
      i = static_cast<std::size_t>(end - text.c_str());
      rest += '#';
    } else {
      rest += text[i++];
    }
  }
  return rest;
}

}  // namespace

// config/robots/example_plant.yaml is what its header's command makes of
// today's robot.yaml (remade when robot.yaml or the draws change).
TEST(PlantFile, ShippedExampleIsWhatItsCommandMakes) {
  const omni_test::TempDir dir("omni_plant_example");
  const std::string shipped = kConfig + "/robots/example_plant.yaml";
  const std::string made = dir.file("example_plant.yaml");
  std::string out;
  ASSERT_EQ(shell("cd " + q(kConfig + "/..") + " && " + q(OMNI_CLI_EXE) +
                      " plant --seed 7 --config config/robot.yaml --out " + q(made),
                  out),
            0)
      << out;
  std::string text = readAll(made);
  const auto at = text.find(made);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, made.size(), "config/robots/example_plant.yaml");
  // The text exactly; the numbers to float precision: the drawn terms are
  // single-precision values, and their last bits follow the compiler's
  // floating-point contraction (the sanitized build draws a bias 2e-10 off).
  std::vector<double> made_numbers, shipped_numbers;
  EXPECT_EQ(numbersOut(text, made_numbers), numbersOut(readAll(shipped), shipped_numbers))
      << "remake it: omni plant --seed 7 --config config/robot.yaml "
         "--out config/robots/example_plant.yaml";
  ASSERT_EQ(made_numbers.size(), shipped_numbers.size());
  for (std::size_t i = 0; i < made_numbers.size(); ++i) {
    EXPECT_NEAR(made_numbers[i], shipped_numbers[i], 1e-6 * std::fabs(shipped_numbers[i]))
        << "number " << i << " of the file";
  }
}

TEST(PlantFile, BadInputIsRefusedByName) {
  const omni_test::TempDir dir("omni_plant_bad");
  std::string out;
  EXPECT_EQ(omni("plant --help", out), 0);
  EXPECT_NE(out.find("usage: omni plant"), std::string::npos) << out;
  EXPECT_EQ(omni("plant --seed 1", out), 2);
  EXPECT_NE(out.find("--out FILE is required"), std::string::npos) << out;
  EXPECT_EQ(omni("plant --seed -1 --out " + q(dir.file("x.yaml")), out), 2);
  EXPECT_NE(out.find("--seed"), std::string::npos) << out;
  EXPECT_EQ(omni("plant --noise nosuch --out " + q(dir.file("x.yaml")), out), 2);
  EXPECT_NE(out.find("nosuch"), std::string::npos) << out;
  EXPECT_EQ(omni("plant --out " + q(dir.file("two\nlines.yaml")), out), 2);
  EXPECT_NE(out.find("--out: control characters"), std::string::npos) << out;
  EXPECT_EQ(omni("plant --out " + q(dir.file("no/such/dir/x.yaml")), out), 1);
  EXPECT_NE(out.find("no/such/dir"), std::string::npos) << out;
  // A plant file is one robot already: not a base for another.
  const std::string plant = makePlant(dir, "p.yaml", "--seed 2");
  EXPECT_EQ(omni("plant --plant " + q(plant) + " --out " + q(dir.file("pp.yaml")), out), 2);
  EXPECT_NE(out.find("drawn"), std::string::npos) << out;
  // A bad drawn value stops a run before it drives, naming file, line and key.
  std::string text = readAll(plant);
  const auto at = text.find("      diameter_m: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "      diameter_m: -0.058");
  const std::string bad = dir.file("bad.yaml");
  std::ofstream(bad) << text;
  EXPECT_EQ(omni("run " + q(kConfig + "/waypoints/square.yaml") + " --plant " + q(bad), out), 2);
  EXPECT_NE(out.find(bad + ":"), std::string::npos) << out;
  EXPECT_NE(out.find("drawn.followers[0].diameter_m"), std::string::npos) << out;
}

}  // namespace
