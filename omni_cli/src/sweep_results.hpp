// What `omni sweep` and `omni merge` print (docs/sweeps.md): the raw
// per-run results of a grid or of one shard of it (JSON that `omni merge`
// reads back), and the report of each cell over its seeds (table, JSON, CSV).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "omni_config/output_file.hpp"
#include "omni_cli/runner.hpp"
#include "sweep_file.hpp"

namespace omni {
namespace cli {

/// The metrics of one run that the report summarises (SI units).
struct SweepRun {
  std::size_t index = 0;  ///< run index in the grid (cell * seed_count + seed offset)
  std::uint64_t seed = 0;
  bool reached = false;
  double max_cross_track_error_m = 0.0;
  double final_position_error_m = 0.0;
  double final_heading_error_deg = 0.0;
  double odometry_drift_m = 0.0;
};

SweepRun sweepRun(std::size_t index, const RunResult& r);

/// A cell's labels, as the report names it.
struct SweepCell {
  std::string route, route_file, robot, control, noise;
};

/// What a report is made of: the grid's labels and the runs, by index. A
/// shard's file holds the same with `runs` its share only.
struct SweepResults {
  std::string fingerprint;
  int first_seed = 1;
  int seed_count = 1;
  std::vector<SweepCell> cells;
  std::vector<SweepRun> runs;
  std::size_t runCount() const { return cells.size() * static_cast<std::size_t>(seed_count); }
};

/// The grid's labels (route names from the loaded routes) and no runs yet.
SweepResults sweepHeader(const SweepGrid& g, const std::vector<Route>& routes);

/// The raw results: a JSON object with the fingerprint, the shard "K/N",
/// the labels and every run of `r` (round-trip numbers).
void writeSweepRuns(std::ostream& o, const SweepResults& r, const std::string& shard);

/// Reads a file written by writeSweepRuns (ConfigError in the one format).
SweepResults readSweepRuns(const std::string& file);

/// The report of `r` (every run of the grid, by index): a table, JSON or CSV.
void printSweepTable(std::ostream& o, const SweepResults& r);
void printSweepJson(std::ostream& o, const SweepResults& r);
void printSweepCsv(std::ostream& o, const SweepResults& r);

/// `omni sweep`'s and `omni merge`'s report: the table (or JSON with `json`)
/// on `out`, and the CSV into `csv` when given (committed here).
void writeSweepReport(std::ostream& out, const SweepResults& r, bool json, config::OutputFile* csv);

/// "run 4 (square r0 default realistic, seed 2)", for messages.
std::string sweepRunLabel(const SweepResults& r, std::size_t index);

}  // namespace cli
}  // namespace omni
