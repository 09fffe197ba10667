// `omni plant`: writes one simulated robot to a file, so that it can be
// driven many times (docs/simulator.md, "The plant file"). The file is the
// base robot.yaml as written plus a `drawn:` section with every systematic
// term its seed draws under the noise profile; given as --plant, the
// simulator builds exactly that robot and the run's seed draws only noise.
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "omni_config/output_file.hpp"
#include "omni_config/args.hpp"
#include "omni_host/backend.hpp"
#include "omni_sim/plant.hpp"
#include "omni_sim/sim_config.hpp"
#include "options.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kPlantUsage =
    "usage: omni plant --out FILE [--seed N] [--noise PROFILE] [--plant BASE] [--config FILE]\n"
    "\n"
    "Writes one simulated robot (docs/simulator.md, \"The plant file\"): the BASE\n"
    "robot as written, plus a `drawn:` section with every systematic term seed N\n"
    "draws under the noise profile: the IMU's sensitivity matrices [1], gyro\n"
    "nonlinearity [fraction of full scale], initial gyro [rad/s] and accelerometer\n"
    "[m/s^2] biases, the magnetometer's hard [T] and soft iron, and each follower's\n"
    "true contact point [m], rolling direction, diameter [m] and mean slip. Every\n"
    "number at full precision. Given as --plant to omni run, omni calibrate, omni\n"
    "mcu-emulator (or the ROS driver's ~plant_file), the simulator builds exactly\n"
    "that robot and the run's --seed draws only its noise: with the same seed and\n"
    "profile, a run on FILE is the run without --plant, bit for bit.\n"
    "\n"
    "options:\n"
    "  --out FILE         the plant file to write (required)\n"
    "  --seed N           seed the terms are drawn from (default 1, as omni run's)\n"
    "  --noise PROFILE    ideal | realistic | paper-like | FILE: the tolerances drawn\n"
    "                     (default realistic)\n"
    "  --plant BASE       the robot drawn around (default: --config; it must not hold\n"
    "                     a drawn: section itself)\n"
    "  --config FILE      robot.yaml; profile names resolve next to it\n"
    "                     (default <config>/robot.yaml)\n";

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw UsageError("cannot read " + path);
  return text.str();
}

/// The header records these values in YAML comments: a control character
/// (a line break) would end the comment and put text into the robot.
void requireOneLine(const std::string& option, const std::string& value) {
  for (char c : value) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      std::string message = option;
      message += ": control characters (line breaks) are not allowed, got '";
      message += value;
      throw UsageError(message + "'");
    }
  }
}

/// The lines above the base robot: what made the file, and how to remake it.
std::string header(const host::BackendOptions& o, const std::string& out_path) {
  return "# One simulated robot, made by\n"
         "#   omni plant --seed " +
         std::to_string(o.seed) + " --noise " + o.noise + " --plant " + host::plantYaml(o) +
         " --out " + out_path +
         "\n"
         "# (seed " +
         std::to_string(o.seed) + ", noise profile " + o.noise +
         "): the robot below as written, plus its drawn\n"
         "# systematic terms (drawn:, at the end). As --plant, the simulator builds exactly\n"
         "# this robot; the run's --seed draws only noise (docs/simulator.md).\n\n";
}

}  // namespace

int cmdPlant(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help"}, {"out", "seed", "noise", "plant", "config"});
  if (printedHelp(a, kPlantUsage, {config::kExitOk, config::kExitFailure, config::kExitUsage}))
    return 0;
  if (!a.positional().empty()) throw UsageError("plant: unexpected argument " + a.positional()[0]);
  const std::string out_path = a.value("out", "");
  if (out_path.empty()) throw UsageError("plant: --out FILE is required");
  host::BackendOptions o;
  o.robot_yaml = configPath(a, "config", "robot.yaml");
  o.plant_yaml = a.value("plant", "");
  o.noise = noiseOption(a);
  o.seed = seedOption(a);
  requireOneLine("--out", out_path);
  requireOneLine("--plant", host::plantYaml(o));
  requireOneLine("--noise", o.noise);
  sim::SimConfig cfg;
  try {
    cfg = sim::loadPlantConfig(host::plantYaml(o), o.robot_yaml, o.noise);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (cfg.drawn) {
    throw UsageError("--plant " + host::plantYaml(o) +
                     ": already one drawn robot (it has a drawn: section); give the robot it "
                     "was made from");
  }
  std::string base = fileText(host::plantYaml(o));
  if (!base.empty() && base.back() != '\n') base += '\n';
  config::OutputFile out(out_path);
  out.write(header(o, out_path) + base + "\n" +
            config::formatDrawnSection(sim::drawSystematicTerms(cfg, o.seed)));
  out.commit();
  std::cout << "wrote " << out_path << ": " << host::plantYaml(o) << " with the terms of seed "
            << o.seed << " under noise " << o.noise << "\n";
  return 0;
}

}  // namespace cli
}  // namespace omni
