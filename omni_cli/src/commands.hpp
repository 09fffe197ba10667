// The commands of `omni`, one file each (run.cpp, ik.cpp, fk.cpp,
// motor_test.cpp, tune.cpp, mcu_emulator.cpp, probe.cpp, calibrate.cpp, plant.cpp,
// sweep.cpp, sweep_merge.cpp);
// main.cpp dispatches to them. Each returns the exit code or throws
// UsageError (exit 2) or std::runtime_error (exit 1).
#pragma once

namespace omni {
namespace cli {

int cmdRun(int argc, char** argv);
int cmdIk(int argc, char** argv);
int cmdFk(int argc, char** argv);
int cmdMotorTest(int argc, char** argv);
int cmdTune(int argc, char** argv);
int cmdMcuEmulator(int argc, char** argv);
int cmdProbe(int argc, char** argv);
int cmdCalibrate(int argc, char** argv);
int cmdPlant(int argc, char** argv);
int cmdSweep(int argc, char** argv);
int cmdMerge(int argc, char** argv);

}  // namespace cli
}  // namespace omni
