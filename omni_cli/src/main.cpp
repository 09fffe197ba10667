// The `omni` command: waypoint runs in the simulator (or on the robot), the
// paper's tests, kinematics, the motor table and the Ziegler-Nichols tuning.
// Exit codes: 0 success, 1 runtime failure, 2 bad input (usage or file),
// 3 a run completed but some waypoint was not reached.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "omni_cli/output_file.hpp"
#include "omni_cli/report.hpp"
#include "omni_cli/route.hpp"
#include "omni_cli/runner.hpp"
#include "omni_host/calibration.hpp"
#include "omni_host/host_config.hpp"
#include "omni_host/stop_signals.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kUsage =
    "usage: omni <command> [options]\n"
    "\n"
    "commands:\n"
    "  run FILE...         execute waypoint files and report how well they were followed\n"
    "  ik VX VY WZ         inverse kinematics: body twist (m/s, m/s, rad/s) -> wheel speeds\n"
    "  fk W1 W2 W3 W4      forward kinematics: wheel speeds (rad/s) -> body twist\n"
    "  motor-test          the paper's Table II on the simulated motors\n"
    "  tune                Ziegler-Nichols tuning of the simulated motor (and relay feedback)\n"
    "  mcu-emulator        the master microcontroller emulator on a pseudo-terminal\n"
    "  calibrate           find the robot's follower and IMU errors, write a calibration file\n"
    "  probe               check the serial link to the microcontroller (versions, rates, "
    "counters)\n"
    "\n"
    "'omni <command> --help' describes each command. Exit codes: 0 success,\n"
    "1 runtime failure, 2 bad input, 3 a waypoint was not reached.\n";

constexpr const char* kRunUsage =
    "usage: omni run FILE... [options]\n"
    "\n"
    "Executes waypoint files (YAML; see config/waypoints/*.yaml) and reports, against\n"
    "the simulator's ground truth, whether every waypoint was reached, the final\n"
    "position and heading error, the cross-track error to the reference polyline,\n"
    "the odometry drift, distance and time, beside the paper's published numbers.\n"
    "\n"
    "options:\n"
    "  --backend sim|serial   robot I/O backend (default sim)\n"
    "  --port DEV             serial device (with --backend serial)\n"
    "  --baud N               serial line rate (default 115200)\n"
    "  --config FILE          robot parameters (default <config>/robot.yaml)\n"
    "  --control FILE         control parameters (default <config>/control.yaml)\n"
    "  --calibration FILE     this robot's calibration (omni calibrate --out): follower\n"
    "                         diameters, directions, lever arms, gyro scale, accelerometer\n"
    "                         level, magnetometer; refused if made for another robot.yaml\n"
    "  --noise PROFILE        ideal | realistic | paper-like | FILE (default realistic)\n"
    "  --plant FILE           robot.yaml of the robot the simulator builds (same schema and\n"
    "                         checks as --config), while the host believes --config's\n"
    "                         (default: --config's file)\n"
    "  --seed N               seed of every random source (default 1)\n"
    "  --trials N             Monte Carlo over seeds N, N+1, ... (default 1)\n"
    "  --paper-estimator      drive with the paper's literal odometry and fusion (eq. 13-19)\n"
    "  --out DIR              write DIR/<name>.csv and a plot DIR/<name>.svg (checked before\n"
    "                         the runs; an unwritable DIR is exit 1)\n"
    "  --json                 print one JSON object per file (an array for several)\n"
    "  --quiet                no progress bar\n"
    "\n"
    "<config> is $OMNI_ROBOT_CONFIG_DIR, else the installed share/omni_robot/config.\n";

void progress(bool show, int done, int total) {
  if (!show) return;
  const int width = 30;
  const int filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r[%.*s%*s] %d/%d runs", filled, "##############################",
               width - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int cmdRun(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "paper-estimator", "json", "quiet"},
               {"backend", "port", "baud", "config", "control", "calibration", "noise", "seed",
                "trials", "out", "plant"});
  if (a.flag("help")) {
    std::cout << kRunUsage;
    return 0;
  }
  if (a.positional().empty()) throw UsageError("run: no waypoint file given (see omni run --help)");

  RunOptions opt;
  opt.host = hostConfig(a);
  try {
    host::applyCalibrationFile(a.value("calibration", ""), opt.host);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  opt.paper_estimator = a.flag("paper-estimator");
  try {
    opt.backend.kind = host::parseBackendKind(a.value("backend", "sim"), "--backend");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  opt.backend.robot_yaml = opt.host.robot_file;
  opt.backend.noise = a.value("noise", "realistic");
  opt.backend.plant_yaml = a.value("plant", "");
  if (!opt.backend.plant_yaml.empty() && opt.backend.kind != host::BackendKind::Sim) {
    throw UsageError("--plant: only with --backend sim (the serial backend's plant is the robot)");
  }
  opt.backend.port = a.value("port", "");
  if (opt.backend.kind == host::BackendKind::Serial && opt.backend.port.empty()) {
    throw UsageError("--backend serial needs --port DEV");
  }
  opt.backend.baud =
      static_cast<int>(Args::count("--baud", a.value("baud", "115200"), 1200, 4000000));
  const std::uint64_t seed = Args::count("--seed", a.value("seed", "1"), 0, UINT64_MAX / 2);
  const int trials = static_cast<int>(Args::count("--trials", a.value("trials", "1"), 1, 100000));
  const std::string out_dir = a.value("out", "");
  opt.record = !out_dir.empty();

  // Parse, place and time every file before running anything: a bad file writes nothing.
  std::vector<Route> routes;
  try {
    for (const std::string& f : a.positional()) routes.push_back(loadRoute(f));
    checkRoutesRunTime(routes, opt.host);
    if (opt.backend.kind == host::BackendKind::Sim) checkRoutesFit(routes, opt.backend);
  } catch (const RouteError& e) {
    throw UsageError(e.what());
  }
  // An unwritable --out fails now, not after the runs (exit 1, WriteError).
  if (!out_dir.empty()) checkOutputDirectory(out_dir);

  const bool bar = !a.flag("quiet") && isatty(STDERR_FILENO) && trials > 1;
  std::vector<FileResults> results;
  std::vector<std::string> written;
  int done = 0;
  const int total = trials * static_cast<int>(routes.size());
  const host::StopSignals stop_signals;  // Ctrl-C: wheels stopped, outputs written, exit 130/143
  for (const Route& r : routes) {
    FileResults fr;
    const std::string stem = artefactStem(r.name);
    std::vector<RunRow> plotted;  // the first trial's rows, for the plot
    for (int t = 0; t < trials && host::StopSignals::pending() == 0; ++t) {
      opt.backend.seed = seed + static_cast<std::uint64_t>(t);
      std::optional<CsvArtefact> csv;
      if (opt.record) {
        RunResult header;
        header.name = r.name;
        header.mode = r.mode_name;
        header.noise = opt.backend.kind == host::BackendKind::Sim ? opt.backend.noise : "n/a";
        header.seed = opt.backend.seed;
        header.estimator = opt.paper_estimator ? "paper" : "omni";
        const std::string name = trials > 1 ? stem + "-seed" + std::to_string(header.seed) : stem;
        csv.emplace((std::filesystem::path(out_dir) / (name + ".csv")).string(), header);
        opt.row_sink = [&csv, &plotted, t](const RunRow& row) {
          csv->add(row);
          if (t == 0) plotted.push_back(row);
        };
      }
      fr.trials.push_back(runRoute(r, opt));
      if (csv) written.push_back(csv->close());
      progress(bar, ++done, total);
    }
    if (opt.record && !fr.trials.empty()) {
      written.push_back(writeSvgPlot((std::filesystem::path(out_dir) / (stem + ".svg")).string(),
                                     fr.first(), plotted));
    }
    if (!fr.trials.empty()) results.push_back(std::move(fr));
    if (host::StopSignals::pending() != 0) break;
  }

  if (a.flag("json")) {
    printJson(std::cout, results);
  } else {
    printReport(std::cout, results);
    for (const std::string& f : written) std::cout << "  wrote " << f << "\n";
  }
  if (host::StopSignals::pending() != 0) {
    std::cerr << "omni: stopped by signal " << host::StopSignals::pending()
              << " (wheels stopped)\n";
    return host::StopSignals::exitCode();
  }
  for (const FileResults& fr : results) {
    for (const RunResult& r : fr.trials) {
      if (!r.reached) return 3;
    }
  }
  return 0;
}

int dispatch(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (cmd == "run") return cmdRun(argc, argv);
  if (cmd == "ik") return cmdIk(argc, argv);
  if (cmd == "fk") return cmdFk(argc, argv);
  if (cmd == "motor-test") return cmdMotorTest(argc, argv);
  if (cmd == "tune") return cmdTune(argc, argv);
  if (cmd == "mcu-emulator") return cmdMcuEmulator(argc, argv);
  if (cmd == "probe") return cmdProbe(argc, argv);
  if (cmd == "calibrate") return cmdCalibrate(argc, argv);
  throw UsageError("unknown command '" + cmd + "' (see omni --help)");
}

}  // namespace
}  // namespace cli
}  // namespace omni

int main(int argc, char** argv) {
  int rc = 0;
  try {
    rc = omni::cli::dispatch(argc, argv);
  } catch (const omni::cli::UsageError& e) {
    std::cerr << "omni: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omni: " << e.what() << "\n";
    return 1;
  }
  // A report that did not reach its reader is a failure (stdout on a full disk, a closed pipe).
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "omni: cannot write the standard output: " << std::strerror(errno) << "\n";
    return 1;
  }
  return rc;
}
