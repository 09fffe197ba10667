// Uses omni_core from its install tree: IK then FK of the paper's base must
// round-trip a twist. Exit code 0 on success.
#include <cmath>
#include <cstdio>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"

int main() {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(0.05, 0.24));
  const omni::Twist2 twist{0.3, -0.2, 0.5};
  const omni::Twist2 back = kin.forward(kin.inverse(twist));
  const double err = std::abs(back.vx_m_s - twist.vx_m_s) + std::abs(back.vy_m_s - twist.vy_m_s) +
                     std::abs(back.wz_rad_s - twist.wz_rad_s);
  std::printf("consumer: FK(IK(v)) error %.3g\n", err);
  return err < 1e-12 ? 0 : 1;
}
