// The `omni` command: the dispatcher to the commands (one file each, see
// commands.hpp), the help and the version. Waypoint runs in the simulator (or
// on the robot), the paper's tests, kinematics, the motor table, the
// Ziegler-Nichols tuning, the emulator, the link probe and the calibration.
// Exit codes: omni_config/help_text.hpp's table (omni --help lists them all).
// Every error is printed here, once, as "omni COMMAND: MESSAGE".
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "omni_config/terminal_text.hpp"
#include "omni_config/version.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kUsage =
    "usage: omni <command> [options]\n"
    "       omni --version\n"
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
    "options:\n"
    "  -h, --help          this text ('omni <command> --help' describes each command)\n"
    "  --version           the version (package.xml and git describe at build time)\n"
    "\n"
    "'omni <command> --help' lists the exit codes that command uses; below, all of them.\n";

std::string topHelp() { return config::helpText(kUsage, config::allExitCodes()); }

/// argv[1] names no command: its error has no command prefix.
class UnknownCommand : public UsageError {
 public:
  using UsageError::UsageError;
};

int dispatch(const std::string& cmd, int argc, char** argv) {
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
  throw UnknownCommand("unknown command '" + cmd + "' (see omni --help)");
}

/// `message` without the prefixes lower layers put on their messages
/// ("omni: ", "omni CMD: ", "CMD: " at the start; "omni: " after a ": "
/// inside, e.g. "--side: omni: parameter ..."): main prints the one prefix.
std::string withoutPrefixes(std::string message, const std::string& cmd) {
  std::vector<std::string> prefixes = {"omni: "};
  if (!cmd.empty()) prefixes.insert(prefixes.end(), {"omni " + cmd + ": ", cmd + ": "});
  for (bool stripped = true; stripped;) {
    stripped = false;
    for (const std::string& p : prefixes) {
      if (message.rfind(p, 0) != 0) continue;
      message.erase(0, p.size());
      stripped = true;
    }
  }
  for (auto at = message.find(": omni: "); at != std::string::npos;
       at = message.find(": omni: ", at)) {
    message.erase(at + 2, 6);
  }
  return message;
}

/// "omni CMD: MESSAGE" (or "omni: MESSAGE" before a command is known), its
/// control characters escaped: a message may quote a file's text.
void printError(const std::string& cmd, const std::string& message) {
  std::cerr << (cmd.empty() ? std::string("omni") : "omni " + cmd) << ": "
            << config::escapeForTerminal(withoutPrefixes(message, cmd)) << "\n";
}

/// The command argv[1] names (the prefix of its errors), "" if none.
std::string shownCommand(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  return argv[1];
}

int runCommand(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << topHelp();
    return config::kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << topHelp();
    return config::kExitOk;
  }
  if (cmd == "--version") {  // `omni COMMAND --version`: printedHelp
    std::cout << "omni " << config::versionString() << "\n";
    return config::kExitOk;
  }
  const std::string shown = shownCommand(argc, argv);
  try {
    return dispatch(cmd, argc, argv);
  } catch (const UnknownCommand& e) {
    printError("", e.what());
    return config::kExitUsage;
  } catch (const UsageError& e) {
    printError(shown, e.what());
    return config::kExitUsage;
  } catch (const std::exception& e) {
    printError(shown, e.what());
    return config::kExitFailure;
  }
}

}  // namespace
}  // namespace cli
}  // namespace omni

int main(int argc, char** argv) {
  const int rc = omni::cli::runCommand(argc, argv);
  // A report that did not reach its reader is a failure (stdout on a full disk, a closed pipe).
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    omni::cli::printError(omni::cli::shownCommand(argc, argv),
                          std::string("cannot write the standard output: ") + std::strerror(errno));
    return omni::config::kExitFailure;
  }
  return rc;
}
