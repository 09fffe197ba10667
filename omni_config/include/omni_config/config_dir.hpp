/// @file config_dir.hpp
/// @brief Where the package's shipped configuration lives: the one lookup
///        every front end (the `omni` command, the emulator, the driver)
///        uses for a file that was not named on its command line.
#pragma once

#include <string>

namespace omni {
namespace config {

/// The package's config directory: $OMNI_ROBOT_CONFIG_DIR if set and not
/// empty, else the installed share/omni_robot/config (if it holds a
/// robot.yaml), else the source tree's config/.
std::string defaultConfigDir();

}  // namespace config
}  // namespace omni
