// `omni merge FILE...`: joins the raw results of `omni sweep --shard K/N`
// runs into the report the unsharded sweep prints, after checking that the
// files are of one grid (same fingerprint) and hold each of its runs
// exactly once (docs/sweeps.md).
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omni_config/args.hpp"
#include "options.hpp"
#include "sweep_results.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kMergeUsage =
    "usage: omni merge FILE... [options]\n"
    "\n"
    "Joins the raw results of 'omni sweep FILE --shard K/N' (--json or --out) and\n"
    "prints the report of the whole sweep, the same as the unsharded sweep's. The\n"
    "files must be of one sweep (the same grid fingerprint: the sweep file, the\n"
    "files it names, the seeds) and hold every run of it exactly once.\n"
    "\n"
    "options:\n"
    "  --json          the report as JSON\n"
    "  --csv FILE      also write the report as CSV\n"
    "\n"
    "A missing, duplicated or foreign shard is bad input (exit 2).\n";

/// How many missing runs a message lists by name.
constexpr std::size_t kListedMissing = 10;

std::string fileList(const std::vector<std::string>& files) {
  std::string s;
  for (const std::string& f : files) s += (s.empty() ? "" : ", ") + f;
  return s;
}

SweepResults readShard(const std::string& file) {
  try {
    return readSweepRuns(file);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

/// Every run of the grid once, by index; a UsageError names the runs and files otherwise.
SweepResults mergeShards(const std::vector<std::string>& files) {
  SweepResults all = readShard(files[0]);
  std::vector<std::optional<SweepRun>> runs(all.runCount());
  std::vector<std::size_t> owner(all.runCount(), 0);
  for (std::size_t f = 0; f < files.size(); ++f) {
    const SweepResults shard = f == 0 ? all : readShard(files[f]);
    if (shard.fingerprint != all.fingerprint) {
      throw UsageError("merge: " + files[f] + " is of another sweep (grid fingerprint " +
                       shard.fingerprint + ", " + files[0] + " has " + all.fingerprint + ")");
    }
    for (const SweepRun& r : shard.runs) {
      if (runs[r.index]) {
        throw UsageError("merge: " + sweepRunLabel(all, r.index) + " is in both " +
                         files[owner[r.index]] + " and " + files[f] + " (a shard given twice?)");
      }
      runs[r.index] = r;
      owner[r.index] = f;
    }
  }
  std::vector<std::string> missing;
  all.runs.clear();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i]) {
      all.runs.push_back(*runs[i]);
    } else if (missing.size() <= kListedMissing) {
      missing.push_back(missing.size() < kListedMissing ? sweepRunLabel(all, i) : "...");
    }
  }
  if (all.runs.size() != runs.size()) {
    throw UsageError("merge: " + std::to_string(runs.size() - all.runs.size()) + " of " +
                     std::to_string(runs.size()) + " runs are in none of " + fileList(files) +
                     " (a shard missing?): " + fileList(missing));
  }
  return all;
}

}  // namespace

int cmdMerge(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"csv"});
  if (printedHelp(a, kMergeUsage, {config::kExitOk, config::kExitFailure, config::kExitUsage}))
    return 0;
  if (a.positional().empty())
    throw UsageError("merge: no shard file given (see omni merge --help)");
  std::optional<config::OutputFile> csv;
  const SweepResults all = mergeShards(a.positional());
  if (a.has("csv")) csv.emplace(a.value("csv", ""));
  writeSweepReport(std::cout, all, a.flag("json"), csv ? &*csv : nullptr);
  return 0;
}

}  // namespace cli
}  // namespace omni
