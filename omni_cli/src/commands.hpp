// Subcommands of `omni` other than `run` (commands.cpp), and helpers shared
// with it.
#pragma once

#include <vector>

#include "omni_cli/route.hpp"
#include "omni_host/backend.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace cli {

int cmdIk(int argc, char** argv);
int cmdFk(int argc, char** argv);
int cmdMotorTest(int argc, char** argv);
int cmdTune(int argc, char** argv);
int cmdMcuEmulator(int argc, char** argv);
int cmdProbe(int argc, char** argv);  // probe.cpp

/// Throws RouteError for the first route whose run could exceed kMaxRunTimeS.
void checkRoutesRunTime(const std::vector<Route>& routes, const host::HostConfig& host);

/// Throws RouteError for the first route that does not fit the simulator's arena.
void checkRoutesFit(const std::vector<Route>& routes, const host::BackendOptions& backend);

}  // namespace cli
}  // namespace omni
