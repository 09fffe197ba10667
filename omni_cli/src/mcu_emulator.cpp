// `omni mcu-emulator`: the master microcontroller emulator on a
// pseudo-terminal (omni_emulator), with --calibration checked against the
// emulated robot's true values.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "calibration_truth.hpp"
#include "commands.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_config/args.hpp"
#include "omni_config/config_dir.hpp"
#include "omni_core/angles.hpp"
#include "omni_emulator/mcu_emulator.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace cli {
namespace {

/// One line per estimated parameter of a calibration file: value, sigma and,
/// given the plant's true values in the same terms (`truth`), the true value
/// and (est - true) / sigma. Without `truth`
/// those columns read "n/a".
void printCalibration(std::ostream& out, const host::Calibration& c,
                      const host::Calibration* truth) {
  out << "calibration " << c.file << " (created " << c.created_utc << ", robot " << c.robot_file
      << ", backend " << c.backend << "), checked against the emulated robot:\n";
  char line[200];
  auto row = [&](const std::string& name, const host::Estimate& e, const host::Estimate* t,
                 bool angle = false) {
    if (t == nullptr) {
      std::snprintf(line, sizeof line, "  %-32s %14.8g +- %-12.4g true n/a  (est-true)/sigma n/a\n",
                    name.c_str(), e.value, e.sigma);
    } else {
      const double err = angle ? angleDifference(e.value, t->value) : e.value - t->value;
      std::snprintf(
          line, sizeof line, "  %-32s %14.8g +- %-12.4g true %-14.8g (est-true)/sigma %.2f\n",
          name.c_str(), e.value, e.sigma, t->value,
          e.sigma > 0.0 ? err / e.sigma : (err == 0.0 ? 0.0 : std::copysign(HUGE_VAL, err)));
    }
    out << line;
  };
  for (int k = 0; k < kNumFollowers; ++k) {
    const std::string f = "followers[" + std::to_string(k) + "].";
    row(f + "diameter_m", c.followers[k].diameter_m,
        truth != nullptr ? &truth->followers[k].diameter_m : nullptr);
    row(f + "direction_rad", c.followers[k].direction_rad,
        truth != nullptr ? &truth->followers[k].direction_rad : nullptr, true);
    row(f + "lever_arm_m", c.followers[k].lever_arm_m,
        truth != nullptr ? &truth->followers[k].lever_arm_m : nullptr);
  }
  row("gyro_z_scale", c.gyro_z_scale, truth != nullptr ? &truth->gyro_z_scale : nullptr);
  row("accel_level.roll_rad", c.accel_roll_rad,
      truth != nullptr ? &truth->accel_roll_rad : nullptr);
  row("accel_level.pitch_rad", c.accel_pitch_rad,
      truth != nullptr ? &truth->accel_pitch_rad : nullptr);
  if (c.mag_calibrated) {
    row("magnetometer.hard_iron_x_t", c.mag_hard_iron_t[0],
        truth != nullptr ? &truth->mag_hard_iron_t[0] : nullptr);
    row("magnetometer.hard_iron_y_t", c.mag_hard_iron_t[1],
        truth != nullptr ? &truth->mag_hard_iron_t[1] : nullptr);
    std::snprintf(line, sizeof line,
                  "  %-32s [%.6g, %.6g; %.6g, %.6g] +- [%.2g, %.2g; %.2g, %.2g]\n",
                  "magnetometer.soft_iron", c.mag_soft_iron[0], c.mag_soft_iron[1],
                  c.mag_soft_iron[2], c.mag_soft_iron[3], c.mag_soft_iron_sigma[0],
                  c.mag_soft_iron_sigma[1], c.mag_soft_iron_sigma[2], c.mag_soft_iron_sigma[3]);
    out << line;
  } else {
    out << "  magnetometer                     not calibrated\n";
  }
}

/// The emulator's arguments with --calibration taken out (argv[1], its
/// command name, first); --robot is noted but left for the emulator.
std::vector<char*> emulatorArgs(int argc, char** argv, std::string& calibration,
                                std::string& robot) {
  std::vector<char*> rest{argv[1]};
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--calibration") {
      if (i + 1 >= argc) throw UsageError("option --calibration needs a value");
      calibration = argv[++i];
      continue;
    }
    if (a.rfind("--calibration=", 0) == 0) {
      calibration = a.substr(std::string("--calibration=").size());
      continue;
    }
    if (a == "--robot" && i + 1 < argc) robot = argv[i + 1];
    if (a.rfind("--robot=", 0) == 0) robot = a.substr(std::string("--robot=").size());
    rest.push_back(argv[i]);
  }
  return rest;
}

/// The emulated robot's true values: the same plant, noise and seed give
/// the same drawn terms (the emulator's own flag parser reads them; a bad
/// flag is left for the emulator to report).
std::optional<host::Calibration> emulatedTruth(std::vector<char*> args, const host::HostConfig& h) {
  sim::EmulatorOptions eo;
  args.push_back(nullptr);
  if (sim::parseEmulatorArgs(static_cast<int>(args.size()) - 1, args.data(), eo) != 0) {
    return std::nullopt;
  }
  host::BackendOptions bo;
  bo.kind = host::BackendKind::Sim;
  bo.robot_yaml = h.robot_file;
  bo.plant_yaml = eo.plant_yaml;
  bo.noise = eo.noise;
  bo.seed = eo.seed;
  const host::Backend b = host::openBackend(bo);
  return calibrationFromTruth(b.sim->sensorTruth(), h);
}

/// --calibration FILE, read as a host using it would, printed beside the
/// emulated robot's true values (standard error).
void checkCalibration(const std::string& calibration, const std::string& robot,
                      const std::vector<char*>& rest) {
  const std::string dir = config::defaultConfigDir();
  try {
    host::HostConfig h = host::loadHostConfig(
        robot.empty() ? (std::filesystem::path(dir) / "robot.yaml").string() : robot,
        (std::filesystem::path(dir) / "control.yaml").string());
    const host::Calibration c = host::loadCalibration(calibration, h);
    host::HostConfig applied = h;
    host::applyCalibrationFile(calibration, applied);  // what a host using it would check
    const std::optional<host::Calibration> truth = emulatedTruth(rest, h);
    printCalibration(std::cerr, c, truth ? &*truth : nullptr);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

int cmdMcuEmulator(int argc, char** argv) {
  // --calibration is read here, not by the emulator: the file belongs to the
  // host side (omni_calibration), which omni_emulator does not link. The other
  // flags go to the emulator unchanged.
  std::string calibration, robot;
  std::vector<char*> rest = emulatorArgs(argc, argv, calibration, robot);
  if (!calibration.empty()) checkCalibration(calibration, robot, rest);
  rest.push_back(nullptr);
  return sim::runMcuEmulatorCli(static_cast<int>(rest.size()) - 1, rest.data());
}

}  // namespace cli
}  // namespace omni
