// `omni sweep FILE`: a grid of routes x robots x control variants x noise
// profiles over seeds (sweep_file.hpp), every run through the one route
// runner (runner.hpp) on --jobs threads, or only a shard of the runs
// (--shard K/N) for `omni merge` (docs/sweeps.md).
#include <unistd.h>

#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omni_cli/parallel_runs.hpp"
#include "omni_cli/route.hpp"
#include "omni_cli/runner.hpp"
#include "omni_config/args.hpp"
#include "omni_config/config_error.hpp"
#include "omni_host/stop_signals.hpp"
#include "options.hpp"
#include "plant_checks.hpp"
#include "sweep_file.hpp"
#include "sweep_results.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kSweepUsage =
    "usage: omni sweep FILE [options]\n"
    "\n"
    "Runs a grid of routes x robots x control variants x noise profiles, each cell\n"
    "over the same seeds, in the simulator, and reports each cell: mean, p95 and\n"
    "worst of the max cross-track error [cm], final position error [cm], final\n"
    "heading error [deg] and odometry drift [cm], and the runs that did not reach\n"
    "their route. FILE's format: docs/sweeps.md.\n"
    "\n"
    "options:\n"
    "  --jobs N        runs at once, each on its own thread and simulator, 1 to 256\n"
    "                  (default: the processor count); results do not depend on it\n"
    "  --shard K/N     only the runs whose index i has i mod N = K-1 (1 <= K <= N);\n"
    "                  their raw results go to --json or --out, for omni merge\n"
    "  --out FILE      write the raw per-run results (for omni merge) to FILE\n"
    "  --json          the report as JSON (with --shard: the raw results)\n"
    "  --csv FILE      also write the report as CSV (not with --shard)\n"
    "  --quiet         no progress bar\n"
    "\n"
    "Routes not reached are counted in the report, not in the exit code (0 once every\n"
    "run is done); after a signal the wheels are stopped and nothing is written.\n";

/// --shard K/N.
struct Shard {
  std::size_t k = 1, n = 1;
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
};

Shard shardOption(const Args& a) {
  if (!a.has("shard")) return Shard{};
  const std::string v = a.value("shard", "");
  const std::size_t slash = v.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw UsageError("no '/'");
    s.k = Args::count("--shard K", v.substr(0, slash), 1, 100000);
    s.n = Args::count("--shard N", v.substr(slash + 1), 1, 100000);
  } catch (const UsageError&) {
    s.k = s.n = 0;
  }
  if (s.k < 1 || s.k > s.n)
    throw UsageError("--shard: expected K/N with 1 <= K <= N <= 100000, got '" + v + "'");
  return s;
}

/// The grid with everything it names read and checked, before any run.
struct SweepPlan {
  SweepGrid grid;
  std::vector<Route> routes;
  std::vector<std::vector<host::HostConfig>> hosts;         ///< [robot][control]
  std::vector<std::vector<host::BackendOptions>> backends;  ///< [robot][noise]
};

SweepPlan loadSweep(const std::string& file) {
  SweepPlan p;
  try {
    p.grid = readSweepFile(file);
    for (const std::string& r : p.grid.routes) p.routes.push_back(loadRoute(r));
    for (std::size_t r = 0; r < p.grid.robots.size(); ++r) {
      p.hosts.emplace_back();
      for (std::size_t c = 0; c < p.grid.controls.size(); ++c) {
        p.hosts[r].push_back(sweepHostConfig(p.grid, r, c));
        checkRoutesRunTime(p.routes, p.hosts[r].back());
      }
      p.backends.emplace_back();
      for (const std::string& n : p.grid.noise) {
        host::BackendOptions bo;
        bo.kind = host::BackendKind::Sim;
        bo.robot_yaml = p.grid.robot_yaml;
        bo.plant_yaml = p.grid.robots[r].plant;
        bo.noise = n;
        checkRoutesFit(p.routes, bo);
        p.backends[r].push_back(bo);
      }
    }
  } catch (const std::runtime_error& e) {  // ConfigError, RouteError, an unreadable file
    if (dynamic_cast<const UsageError*>(&e) != nullptr) throw;
    throw UsageError(e.what());
  }
  return p;
}

/// Run `index` of the grid: its cell's options, its seed.
RunResult runOne(const SweepPlan& p, std::size_t index) {
  const SweepGrid& g = p.grid;
  const auto seeds = static_cast<std::size_t>(g.seed_count);
  const CellIndex c = cellIndex(g, index / seeds);
  RunOptions opt;
  opt.host = p.hosts[c.robot][c.control];
  opt.backend = p.backends[c.robot][c.noise];
  opt.backend.seed = static_cast<std::uint64_t>(g.first_seed) + index % seeds;
  return runRoute(p.routes[c.route], opt);
}

}  // namespace

int cmdSweep(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json", "quiet"}, {"jobs", "shard", "out", "csv"});
  if (printedHelp(a, kSweepUsage,
                  {config::kExitOk, config::kExitFailure, config::kExitUsage,
                   config::kExitSigint, config::kExitSigterm}))
    return 0;
  if (a.positional().size() != 1)
    throw UsageError("sweep: expected one sweep file (see omni sweep --help)");
  const int jobs = jobsOption(a.value("jobs", ""));
  const Shard shard = shardOption(a);
  if (a.has("shard") && !a.flag("json") && !a.has("out"))
    throw UsageError(
        "--shard: give --json or --out FILE for its raw results (omni merge reads them)");
  if (a.has("shard") && a.has("csv"))
    throw UsageError("--csv: not with --shard (omni merge --csv writes the report of all shards)");
  const SweepPlan plan = loadSweep(a.positional()[0]);
  // Unwritable outputs fail now, not after the runs (exit 1, config::WriteError).
  std::optional<config::OutputFile> out, csv;
  if (a.has("out")) out.emplace(a.value("out", ""));
  if (a.has("csv")) csv.emplace(a.value("csv", ""));

  std::vector<std::size_t> mine;  // this shard's run indices, ascending
  for (std::size_t i = shard.k - 1; i < plan.grid.runCount(); i += shard.n) mine.push_back(i);
  SweepResults results = sweepHeader(plan.grid, plan.routes);
  results.runs.resize(mine.size());
  ProgressBar bar(!a.flag("quiet") && isatty(STDERR_FILENO), mine.size());
  const host::StopSignals stop_signals;  // Ctrl-C: every run's wheels stopped, exit 130/143
  runIndexed(mine.size(), jobs, [&](std::size_t j) {
    results.runs[j] = sweepRun(mine[j], runOne(plan, mine[j]));
    bar.step();
  });
  if (host::StopSignals::pending() != 0) {
    std::cerr << "omni: stopped by signal " << host::StopSignals::pending()
              << " (wheels stopped, nothing written)\n";
    return host::StopSignals::exitCode();
  }
  if (out) {
    std::ostringstream text;
    writeSweepRuns(text, results, shard.text());
    out->write(text.str());
    out->commit();
  }
  if (a.has("shard")) {
    if (a.flag("json")) writeSweepRuns(std::cout, results, shard.text());
    return 0;
  }
  writeSweepReport(std::cout, results, a.flag("json"), csv ? &*csv : nullptr);
  return 0;
}

}  // namespace cli
}  // namespace omni
