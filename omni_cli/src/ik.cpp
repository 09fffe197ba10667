// `omni ik VX VY WZ`: wheel speeds for a body twist.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "omni_cli/report.hpp"
#include "omni_config/args.hpp"
#include "omni_config/help_text.hpp"
#include "omni_core/units.hpp"
#include "options.hpp"
#include "wheel_kinematics.hpp"

namespace omni {
namespace cli {
namespace {

constexpr const char* kIkUsage =
    "usage: omni ik VX VY WZ [--json] [--config FILE]\n\n"
    "Wheel speeds for a body twist: VX forward [m/s], VY left [m/s], WZ counter-clockwise\n"
    "[rad/s] (REP-103). Wheel order of the paper's eq. (5): 1 front-right, 2 rear-right,\n"
    "3 rear-left, 4 front-left; w_i = (sin a_i vx + cos a_i vy + d wz) / R.\n"
    "\n"
    "options:\n"
    "  --json                 one JSON object: wheel_speeds_rad_s, wheel_speeds_rpm, ...\n"
    "  --config FILE          robot.yaml for R [m], d [m] (default <config>/robot.yaml)\n";

void printIkJson(const double* rads, const double* rpm, const host::WheelGeometry& g) {
  std::cout << "{\"wheel_speeds_rad_s\": " << jsonArray(rads, 4)
            << ", \"wheel_speeds_rpm\": " << jsonArray(rpm, 4)
            << ", \"wheel_radius_m\": " << jsonNumber(g.radius_m)
            << ", \"wheel_distance_m\": " << jsonNumber(g.distance_m)
            << ", \"wheel_angles_deg\": " << jsonArray(presets::kPaperAlphaDeg.data(), 4) << "}\n";
}

void printIkText(const Twist2& t, const double* rads, const double* rpm,
                 const host::WheelGeometry& g) {
  std::printf("twist: vx %.4f m/s, vy %.4f m/s, wz %.4f rad/s (R = %.4f m, d = %.4f m)\n", t.vx_m_s,
              t.vy_m_s, t.wz_rad_s, g.radius_m, g.distance_m);
  const char* names[4] = {"1 front-right", "2 rear-right", "3 rear-left", "4 front-left"};
  for (int i = 0; i < 4; ++i) {
    std::printf("  wheel %-14s a = %5.1f deg  %9.4f rad/s  %9.3f rpm\n", names[i],
                presets::kPaperAlphaDeg[i], rads[i], rpm[i]);
  }
}

}  // namespace

int cmdIk(int argc, char** argv) {
  const Args a(argc, argv, 2, {"help", "json"}, {"config"});
  if (printedHelp(a, kIkUsage, {config::kExitOk, config::kExitUsage})) return 0;
  if (a.positional().size() != 3) throw UsageError("expected VX VY WZ (m/s, m/s, rad/s)");
  const Twist2 t{Args::number("VX", a.positional()[0]), Args::number("VY", a.positional()[1]),
                 Args::number("WZ", a.positional()[2])};
  const host::WheelGeometry g = wheelGeometry(a);
  const WheelVector<4> w = kinematicsFor(g).inverse(t);
  double rads[4], rpm[4];
  for (int i = 0; i < 4; ++i) {
    rads[i] = w[i];
    rpm[i] = radPerSecToRpm(w[i]);
    if (!std::isfinite(rpm[i])) {
      throw UsageError("the twist (" + a.positional()[0] + ", " + a.positional()[1] + ", " +
                       a.positional()[2] + ") gives wheel speeds beyond the range of a double");
    }
  }
  if (a.flag("json")) {
    printIkJson(rads, rpm, g);
  } else {
    printIkText(t, rads, rpm, g);
  }
  return 0;
}

}  // namespace cli
}  // namespace omni
