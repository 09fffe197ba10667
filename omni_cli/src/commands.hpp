// Subcommands of `omni` other than `run` (commands.cpp), and helpers shared
// with it.
#pragma once

#include <string>
#include <vector>

#include "omni_cli/route.hpp"
#include "omni_host/backend.hpp"
#include "omni_calibration/calibration.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace cli {

int cmdIk(int argc, char** argv);
int cmdFk(int argc, char** argv);
int cmdMotorTest(int argc, char** argv);
int cmdTune(int argc, char** argv);
int cmdMcuEmulator(int argc, char** argv);
int cmdProbe(int argc, char** argv);      // probe.cpp
int cmdCalibrate(int argc, char** argv);  // calibrate.cpp

/// A simulated plant's true values in the terms of a calibration file (what
/// a perfect `omni calibrate` would write; sigmas zero). calibrate.cpp.
host::Calibration calibrationFromTruth(const host::SimSensorTruth& truth,
                                       const host::HostConfig& nominal);

class Args;
/// --KEY FILE if given, else <config dir>/FILE.
std::string configPath(const Args& a, const char* key, const char* file);
/// robot.yaml (--config) and control.yaml (--control); a bad file is a UsageError.
host::HostConfig hostConfig(const Args& a);

/// Throws RouteError for the first route whose run could exceed kMaxRunTimeS.
void checkRoutesRunTime(const std::vector<Route>& routes, const host::HostConfig& host);

/// Throws RouteError for the first route that does not fit the simulator's arena.
void checkRoutesFit(const std::vector<Route>& routes, const host::BackendOptions& backend);

}  // namespace cli
}  // namespace omni
