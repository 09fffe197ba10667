/// @file version.hpp
/// @brief The version of the build, for --version, `omni probe` and the run
///        report: package.xml's <version> and `git describe` of the source
///        at configure time ("unknown" outside a git checkout), e.g.
///        "0.1.0 (git 517e4d3-dirty)".
#pragma once

#include <string>

namespace omni {
namespace config {

/// "PACKAGE_VERSION (git DESCRIBE)".
std::string versionString();

}  // namespace config
}  // namespace omni
