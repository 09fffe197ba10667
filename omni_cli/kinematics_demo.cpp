// Prints the inverse and forward kinematics of the paper's robot for a few
// twists (the placeholder main job until the simulator lands).
#include <cstdio>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_core/units.hpp"

int main() {
  constexpr double kWheelRadiusM = 0.05;
  constexpr double kWheelDistanceM = 0.24;
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(kWheelRadiusM, kWheelDistanceM));

  std::printf("omni_robot: kinematics of the paper's 4-wheel X base\n");
  std::printf("  wheel radius R = %.3f m, wheel-to-centre distance d = %.3f m\n", kWheelRadiusM,
              kWheelDistanceM);
  std::printf("  wheel order (paper eq. 5): 1 front-right, 2 rear-right, 3 rear-left, 4 front-left\n");
  std::printf("  w_i = (sin(a_i) vx + cos(a_i) vy + d wz) / R,  a = 45, 135, 225, 315 deg\n\n");

  struct Case {
    const char* name;
    omni::Twist2 twist;
  };
  const Case cases[] = {
      {"forward 0.5 m/s", {0.5, 0.0, 0.0}},
      {"strafe left 0.5 m/s", {0.0, 0.5, 0.0}},
      {"spin CCW 1 rad/s", {0.0, 0.0, 1.0}},
      {"diagonal (0.3, 0.3)", {0.3, 0.3, 0.0}},
      {"notes' check (0.3,-0.2,0.5)", {0.3, -0.2, 0.5}},
  };
  std::printf("  %-28s %8s %8s %8s | %8s %8s %8s %8s [rpm] | FK round trip\n", "twist", "vx",
              "vy", "wz", "w1", "w2", "w3", "w4");
  for (const Case& c : cases) {
    const auto w = kin.inverse(c.twist);
    const omni::Twist2 back = kin.forward(w);
    std::printf("  %-28s %8.3f %8.3f %8.3f | %8.2f %8.2f %8.2f %8.2f       | %.3f %.3f %.3f\n",
                c.name, c.twist.vx_m_s, c.twist.vy_m_s, c.twist.wz_rad_s,
                omni::radPerSecToRpm(w[0]), omni::radPerSecToRpm(w[1]),
                omni::radPerSecToRpm(w[2]), omni::radPerSecToRpm(w[3]), back.vx_m_s,
                back.vy_m_s, back.wz_rad_s);
  }
  return 0;
}
