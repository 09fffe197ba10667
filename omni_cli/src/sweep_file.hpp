// The sweep file of `omni sweep` (docs/sweeps.md): a grid of routes x robots
// x control variants x noise profiles, each cell run over the same seeds.
// Read with omni_config's YAML reader: every error is a ConfigError
// "FILE:LINE:COL: key 'a.b' ...". Paths are relative to the sweep file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "omni_cli/runner.hpp"

namespace omni {
namespace cli {

/// A robot of the grid: the plant the simulator builds (robot.yaml schema,
/// like --plant; empty: the host's robot.yaml) and an optional calibration
/// (like --calibration).
struct SweepRobot {
  std::string name;
  std::string plant;
  std::string calibration;
};

/// One `set:` entry of a control variant: a control.yaml key path and the
/// value that replaces the base file's, as written in the sweep file.
struct ControlOverride {
  std::string key;        ///< "limits.max_vx_m_s"
  std::string value;      ///< "0.08"
  std::string sweep_key;  ///< "controls[1].set.limits.max_vx_m_s", for messages
  std::string at;         ///< "SWEEP:LINE:COL" of the value
};

struct SweepControl {
  std::string name;
  std::vector<ControlOverride> set;
};

/// The bounds of a sweep file (each list and the seed count).
inline constexpr std::size_t kMaxSweepEntries = 1000;
inline constexpr int kMaxSweepSeeds = 100000;
/// The bound of cells x seeds (one result of each is held in memory).
inline constexpr std::size_t kMaxSweepRuns = 1000000;

/// A sweep file as read, paths resolved against its directory.
struct SweepGrid {
  std::string file;
  std::string robot_yaml;  ///< the robot the host believes (`config:`, default <config>/robot.yaml)
  std::string control_yaml;  ///< the base control file (`control:`, default <config>/control.yaml)
  std::vector<std::string> routes;  ///< resolved paths
  std::vector<std::string>
      route_labels;  ///< as written in the sweep file (the report's route_file)
  std::vector<SweepRobot> robots;
  std::vector<SweepControl> controls;
  std::vector<std::string> noise;         ///< profile names, or resolved paths
  std::vector<std::string> noise_labels;  ///< as written in the sweep file
  int first_seed = 1;
  int seed_count = 1;
  /// 16 hex digits: FNV-1a 64 of the sweep file's text and of the text of
  /// every file it names, in order (not their paths: shards run on machines
  /// with different directories share it).
  std::string fingerprint;

  std::size_t cellCount() const {
    return routes.size() * robots.size() * controls.size() * noise.size();
  }
  std::size_t runCount() const { return cellCount() * static_cast<std::size_t>(seed_count); }
};

/// Reads `file`; throws ConfigError (bad content) or std::runtime_error (a
/// named file that cannot be read).
SweepGrid readSweepFile(const std::string& file);

/// Where cell `c` is in the grid (cells are route-major, then robot,
/// control, noise; run i is cell i / seed_count, seed first + i % seed_count).
struct CellIndex {
  std::size_t route = 0, robot = 0, control = 0, noise = 0;
};
CellIndex cellIndex(const SweepGrid& g, std::size_t cell);

/// The host configuration of robot `r` with control variant `c`: the base
/// control file with c's overrides applied to its YAML before the control
/// reader reads it (a bad value: ConfigError at the override, naming key,
/// value and range), then r's calibration.
host::HostConfig sweepHostConfig(const SweepGrid& g, std::size_t robot, std::size_t control);

}  // namespace cli
}  // namespace omni
