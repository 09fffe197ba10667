/// @file sim_tune.cpp
/// @brief omni_sim_tune: the Ziegler-Nichols ultimate-gain search on the
///        simulated motor; prints Ku, Pu and the ZN PID gains for robot.yaml.
///   omni_sim_tune [robot.yaml] [--trace KP]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "omni_core/units.hpp"
#include "omni_sim/tuning.hpp"

int main(int argc, char** argv) {
  std::string robot = std::string(OMNI_SIM_DEFAULT_CONFIG_DIR) + "/robot.yaml";
  double trace_kp = -1.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--trace") == 0 && i + 1 < argc) {
      trace_kp = std::strtod(argv[++i], nullptr);
    } else {
      robot = argv[i];
    }
  }
  try {
    const omni::sim::SimConfig cfg = omni::sim::loadSimConfig(robot, "ideal");
    const double sp = omni::rpmToRadPerSec(100.0);
    if (trace_kp > 0.0) {
      const auto tr = omni::sim::pOnlyResponse(cfg, trace_kp, sp, 1.0);
      for (std::size_t k = 0; k < tr.size(); ++k) {
        std::printf("%.4f %.5f\n", k / cfg.simulation.physics_rate_hz, tr[k]);
      }
      return 0;
    }
    const auto u = omni::sim::findUltimateGain(cfg, sp, 0.5, 200.0, 24);
    const auto g = omni::sim::zieglerNicholsPid(u);
    std::printf("Ku = %.4g V/(rad/s)  Pu = %.4g s  (%d runs)\n", u.ku_v_per_rad_s, u.pu_s, u.runs);
    std::printf("ZN PID: kp_v_per_rad_s: %.4g  ti_s: %.4g  td_s: %.4g\n", g.kp, g.ti_s, g.td_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
