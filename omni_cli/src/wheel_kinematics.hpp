// The kinematics of `omni ik` and `omni fk`: the paper's X base (eq. 5) with
// robot.yaml's wheel geometry.
#pragma once

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"
#include "omni_host/host_config.hpp"

namespace omni {
namespace cli {

inline OmniKinematics<4> kinematicsFor(const host::WheelGeometry& g) {
  return OmniKinematics<4>(presets::paperXBase(g.radius_m, g.distance_m));
}

}  // namespace cli
}  // namespace omni
