// The command-line options several `omni` commands share, each read in one
// place with one message per bad value: the robot and control files
// (--config, --control), the seed (--seed) and the backend (--backend,
// --port, --baud, --noise, --seed, --plant). Bad values throw UsageError
// (exit 2) naming the option, its value and what is allowed.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>

#include "omni_config/help_text.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/host_config.hpp"
#include "omni_sim/sim_config.hpp"

namespace omni {
namespace cli {

class Args;

/// true after printing the command's help to stdout if --help (or -h) was
/// given, or the version if --version was: the command then returns 0. The one help format
/// (omni_config/help_text.hpp): `usage` (usage line, description, options
/// with units), then the command's `exit_codes` from the one table, then the
/// version.
/// Without `exit_codes`: 0, 1 and 2 (a command written before the table
/// still compiles and prints the one format).
bool printedHelp(const Args& a, const char* usage,
                 std::initializer_list<int> exit_codes = {config::kExitOk, config::kExitFailure,
                                                          config::kExitUsage});

/// `own` and the options hostConfig() and backendOptions() read, for a
/// command's Args.
std::set<std::string> withBackendOptions(std::set<std::string> own);

/// --KEY FILE if given, else <config dir>/FILE.
std::string configPath(const Args& a, const char* key, const char* file);
/// robot.yaml (--config) and control.yaml (--control); a bad file is a UsageError.
host::HostConfig hostConfig(const Args& a);
/// Only the wheel geometry of --config's robot.yaml (all that kinematics needs).
host::WheelGeometry wheelGeometry(const Args& a);
/// The simulator's model of --config's robot.yaml with a noise profile.
sim::SimConfig simConfig(const Args& a, const std::string& noise);
/// --noise PROFILE (default realistic; the profile is checked where it is loaded).
std::string noiseOption(const Args& a);
/// --seed N, [0, 2^63).
std::uint64_t seedOption(const Args& a);
/// --backend sim|serial with --port/--baud (serial) or --plant/--noise/--seed
/// (sim); robot_yaml is the host's robot.yaml.
host::BackendOptions backendOptions(const Args& a, const host::HostConfig& host);

}  // namespace cli
}  // namespace omni
