// libFuzzer target: robot.yaml, read by both of its readers (the simulator's
// and the host's wheel geometry) with the shipped noise profile and
// control.yaml. Fails only with a std::runtime_error (config::ConfigError);
// an accepted config passes validateSimConfig again.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_util.hpp"
#include "omni_config/config_error.hpp"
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
