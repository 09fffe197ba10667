// libFuzzer target: robot.yaml, read by its one schema (omni_config's
// readRobotSpec) and through the two configs mapped from it (the simulator's,
// with the shipped noise profile, and the host's, with control.yaml). Fails
// only with a config::ConfigError; an accepted spec passes the schema again
// as a spec built in code (checkRobotSpec, validateSimConfig).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_util.hpp"
#include "omni_config/config_error.hpp"
#include "omni_config/robot_spec.hpp"
#include "omni_host/host_config.hpp"
#include "omni_sim/sim_config.hpp"

using namespace omni;

namespace {
const std::string& noiseText() {
  static const std::string t = fuzz::shipped("noise/realistic.yaml");
  return t;
}
const std::string& controlText() {
  static const std::string t = fuzz::shipped("control.yaml");
  return t;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const config::RobotSpec spec = config::parseRobotSpec(text, "robot.yaml");
    try {
      config::checkRobotSpec(spec, "(accepted spec)");
    } catch (const std::exception& e) {
      fuzz::unexpected(e.what());  // accepted once, refused the second time
    }
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  try {
    const sim::SimConfig c = sim::parseSimConfig(text, "robot.yaml", noiseText(), "realistic.yaml");
    try {
      sim::validateSimConfig(c);
    } catch (const std::exception& e) {
      fuzz::unexpected(e.what());  // accepted once, refused the second time
    }
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  try {
    host::parseHostConfig(text, "robot.yaml", controlText(), "control.yaml");
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  return 0;
}
