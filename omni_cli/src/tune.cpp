// `omni tune`: Ziegler-Nichols tuning of the simulated motor, beside relay
// feedback on the same motor model.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "omni_core/units.hpp"
#include "omni_core/ziegler_nichols.hpp"
#include "omni_sim/tuning.hpp"
#include "options.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kTuneUsage =
    "usage: omni tune [--setpoint-rpm 100] [--relay-amplitude-v 4] [--json] [--config "
    "FILE]\n\n"
    "The paper's Ziegler-Nichols procedure on the simulated motor (Sec. IV.A): with I and "
    "D\n"
    "off, raise Kp until the wheel speed oscillates steadily (bisection on the full\n"
    "Bullet simulation, robot spinning in place): Ku and Pu; then Kp = 0.6 Ku, Ti = Pu/2,\n"
    "Td = Pu/8. Beside it, relay feedback (Astrom-Hagglund) on the same motor model.\n"
    "Gains are in the ideal form: Kp in V per rad/s of speed error, Ti and Td in seconds.\n"
    "\n"
    "options:\n"
    "  --setpoint-rpm RPM     wheel speed set point [rpm] (default 100, 0 < RPM < 300)\n"
    "  --relay-amplitude-v V  relay output [V] (default 4, 0 < V <= motor.voltage_limit_v)\n"
    "  --json                 one JSON object: Ku, Pu [s] and the gains\n"
    "  --config FILE          robot parameters (default <config>/robot.yaml)\n";

struct Tuning {
  sim::UltimateGain ultimate;
  PidIdealGains zn;
  RelayAutotuneResult relay;
  PidIdealGains relay_zn;
};

void printTuningJson(const Tuning& r, const sim::SimConfig& cfg) {
  const auto j = [](double v) { return jsonNumber(v); };
  const sim::UltimateGain& u = r.ultimate;
  std::cout << "{\"ziegler_nichols\": {\"ku_v_per_rad_s\": " << j(u.ku_v_per_rad_s)
            << ", \"pu_s\": " << j(u.pu_s) << ", \"kp\": " << j(r.zn.kp)
            << ", \"ti_s\": " << j(r.zn.ti_s) << ", \"td_s\": " << j(r.zn.td_s)
            << ", \"simulations\": " << u.runs
            << "}, \"relay\": {\"ku_v_per_rad_s\": " << j(r.relay.ku)
            << ", \"pu_s\": " << j(r.relay.pu_s) << ", \"kp\": " << j(r.relay_zn.kp)
            << ", \"ti_s\": " << j(r.relay_zn.ti_s) << ", \"td_s\": " << j(r.relay_zn.td_s)
            << ", \"cycles\": " << r.relay.cycles
            << "}, \"configured\": {\"kp\": " << j(cfg.wheel_pid.kp_v_per_rad_s)
            << ", \"ti_s\": " << j(cfg.wheel_pid.ti_s) << ", \"td_s\": " << j(cfg.wheel_pid.td_s)
            << "}}\n";
}

void printTuningText(const Tuning& r, const sim::SimConfig& cfg, double sp_rpm, double amp) {
  const sim::UltimateGain& u = r.ultimate;
  std::printf("Wheel speed loop tuning at %.0f rpm (robot spinning in place)\n", sp_rpm);
  std::printf(
      "                          Ku [V/(rad/s)]   Pu [s]    Kp [V/(rad/s)]   Ti [s]    Td [s]\n");
  std::printf(
      "  Ziegler-Nichols (Bullet)   %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d "
      "simulations)\n",
      u.ku_v_per_rad_s, u.pu_s, r.zn.kp, r.zn.ti_s, r.zn.td_s, u.runs);
  std::printf(
      "  relay feedback (model)     %8.3f     %8.4f     %8.3f      %8.4f  %8.4f   (%d cycles, d = "
      "%.1f V)\n",
      r.relay.ku, r.relay.pu_s, r.relay_zn.kp, r.relay_zn.ti_s, r.relay_zn.td_s, r.relay.cycles,
      amp);
  std::printf("  configured (robot.yaml)                               %8.3f      %8.4f  %8.4f\n",
              cfg.wheel_pid.kp_v_per_rad_s, cfg.wheel_pid.ti_s, cfg.wheel_pid.td_s);
  std::printf("  paper (units not stated)                              %8.3f      %8.4f  %8.4f\n",
              5.0, 2.8, 0.6);
  // The firmware's gain check on each suggestion (docs/firmware.md, gain bounds).
  const auto verdict = [&](const char* name, const PidIdealGains& g) {
    const std::string why = sim::wheelGainRefusal(cfg, g);
    std::printf("  gain check, %s: %s\n", name, why.empty() ? "accepted" : why.c_str());
  };
  verdict("Ziegler-Nichols", r.zn);
  verdict("relay feedback", r.relay_zn);
}

}  // namespace

int cmdTune(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config", "setpoint-rpm", "relay-amplitude-v"});
  if (printedHelp(a, kTuneUsage, {config::kExitOk, config::kExitFailure, config::kExitUsage}))
    return 0;
  const sim::SimConfig cfg = simConfig(a, "ideal");
  const double sp_rpm = Args::number("--setpoint-rpm", a.value("setpoint-rpm", "100"));
  const double amp = Args::number("--relay-amplitude-v", a.value("relay-amplitude-v", "4"));
  if (!(sp_rpm > 0.0 && sp_rpm < 300.0)) throw UsageError("--setpoint-rpm: expected (0, 300) rpm");
  if (!(amp > 0.0 && amp <= cfg.motor.voltage_limit_v)) {
    throw UsageError("--relay-amplitude-v: expected (0, voltage limit] V");
  }
  const double sp = rpmToRadPerSec(sp_rpm);
  Tuning r;
  r.ultimate = sim::findUltimateGain(cfg, sp, 0.5, 200.0, 20);
  r.zn = sim::zieglerNicholsPid(r.ultimate);
  r.relay = sim::relayFeedbackExperiment(cfg, sp, amp);
  r.relay_zn = zieglerNichols(ZieglerNicholsRule::kClassicPid, r.relay.ku, r.relay.pu_s);
  if (a.flag("json")) {
    printTuningJson(r, cfg);
  } else {
    printTuningText(r, cfg, sp_rpm, amp);
  }
  return 0;
}

}  // namespace cli
}  // namespace omni
