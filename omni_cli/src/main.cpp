// The `omni` command: the dispatcher to the commands (one file each, see
// commands.hpp) and the help. Waypoint runs in the simulator (or on the
// robot), the paper's tests, kinematics, the motor table, the
// Ziegler-Nichols tuning, the emulator, the link probe and the calibration.
// Exit codes: 0 success, 1 runtime failure, 2 bad input (usage or file),
// 3 a run completed but some waypoint was not reached.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "omni_config/args.hpp"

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
    "  plant               write one simulated robot (its drawn sensor errors) to a plant file\n"
    "  probe               check the serial link to the microcontroller (versions, rates, "
    "counters)\n"
    "  sweep FILE          a grid of routes x robots x controls x noise over seeds, "
    "or a shard of it\n"
    "  merge FILE...       join the shards of a sweep into its report\n"
    "\n"
    "'omni <command> --help' describes each command. Exit codes: 0 success,\n"
    "1 runtime failure, 2 bad input, 3 a waypoint was not reached.\n";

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
  if (cmd == "plant") return cmdPlant(argc, argv);
  if (cmd == "sweep") return cmdSweep(argc, argv);
  if (cmd == "merge") return cmdMerge(argc, argv);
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
