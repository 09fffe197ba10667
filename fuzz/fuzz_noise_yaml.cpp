// libFuzzer target: a noise profile (omni_sim sim_config.cpp through
// omni_config) with the shipped robot.yaml. Fails only with ConfigError.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_util.hpp"
#include "omni_config/config_error.hpp"
#include "omni_sim/sim_config.hpp"

using namespace omni;

namespace {
const std::string& robotText() {
  static const std::string t = fuzz::shipped("robot.yaml");
  return t;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::SimConfig c = sim::parseSimConfig(robotText(), "robot.yaml", text, "noise.yaml");
    try {
      sim::validateSimConfig(c);
    } catch (const std::exception& e) {
      fuzz::unexpected(e.what());
    }
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  return 0;
}
