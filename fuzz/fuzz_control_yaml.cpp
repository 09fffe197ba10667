// libFuzzer target: control.yaml (omni_host host_config.cpp through
// omni_config) with the shipped robot.yaml. Fails only with ConfigError; an
// accepted config builds the follower and estimator it describes.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_util.hpp"
#include "omni_config/config_error.hpp"
#include "omni_core/pose_estimator.hpp"
#include "omni_core/waypoint_follower.hpp"
#include "omni_host/host_config.hpp"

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
    const host::HostConfig c =
        host::parseHostConfig(robotText(), "robot.yaml", text, "control.yaml");
    try {
      WaypointFollower<64> follower(c.route);
      PoseEstimator estimator(c.estimator);
      (void)follower;
      (void)estimator;
    } catch (const std::exception& e) {
      fuzz::unexpected(e.what());
    }
  } catch (const config::ConfigError&) {
  } catch (const std::exception& e) {
    fuzz::unexpected(e.what());
  }
  return 0;
}
