/// @file version.cpp
/// OMNI_ROBOT_PACKAGE_VERSION and OMNI_ROBOT_GIT_DESCRIBE are defined for this
/// file only (omni_config/CMakeLists.txt), so a new commit recompiles one file.
#include "omni_config/version.hpp"

namespace omni {
namespace config {

std::string versionString() {
  return std::string(OMNI_ROBOT_PACKAGE_VERSION) + " (git " + OMNI_ROBOT_GIT_DESCRIBE + ")";
}

}  // namespace config
}  // namespace omni
