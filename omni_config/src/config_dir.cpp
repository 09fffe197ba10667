#include "omni_config/config_dir.hpp"

#include <cstdlib>
#include <filesystem>

namespace omni {
namespace config {

std::string defaultConfigDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("OMNI_ROBOT_CONFIG_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  // An installed package prefers its own copy; a build tree run from the
  // source checkout falls back to the sources.
  if (fs::exists(fs::path(OMNI_ROBOT_INSTALL_CONFIG_DIR) / "robot.yaml")) {
    return OMNI_ROBOT_INSTALL_CONFIG_DIR;
  }
  return OMNI_ROBOT_SOURCE_CONFIG_DIR;
}

}  // namespace config
}  // namespace omni
