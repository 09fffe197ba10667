#include "omni_host/stall_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omni_core/validation.hpp"

namespace omni {
namespace host {

void validateStallConfig(const StallConfig& c) {
  const double inf = std::numeric_limits<double>::infinity();
  requireInRange("stall.wheel_speed_rad_s", c.wheel_speed_rad_s, 0.0, Bound::kOpen, inf,
                 Bound::kOpen);
  requireInRange("stall.body_speed_m_s", c.body_speed_m_s, 0.0, Bound::kOpen, inf, Bound::kOpen);
  requireInRange("stall.body_rate_rad_s", c.body_rate_rad_s, 0.0, Bound::kOpen, inf, Bound::kOpen);
  requireInRange("stall.hold_s", c.hold_s, 0.0, Bound::kOpen, inf, Bound::kOpen);
}

StallDetector::StallDetector(const StallConfig& config) : cfg_(config) {
  validateStallConfig(cfg_);
}

bool StallDetector::update(double t_s, const std::array<double, kNumWheels>& wheel_speed_rad_s,
                           const Twist2& follower_twist, double yaw_rate_rad_s) {
  double fastest = 0.0;
  for (double w : wheel_speed_rad_s) fastest = std::max(fastest, std::abs(w));
  wheel_speed_rad_s_ = fastest;
  const bool turning = fastest > cfg_.wheel_speed_rad_s;
  // Written so that a NaN reading counts as "moving": no stall from garbage.
  const bool body_still =
      std::hypot(follower_twist.vx_m_s, follower_twist.vy_m_s) < cfg_.body_speed_m_s &&
      std::abs(yaw_rate_rad_s) < cfg_.body_rate_rad_s;
  const double prev_t_s = last_t_s_;
  last_t_s_ = t_s;
  if (!(turning && body_still)) {
    clear();
    return false;
  }
  if (!still_) {
    still_ = true;
    since_s_ = t_s;
    return false;
  }
  if (stalled_) {
    stalled_total_s_ += std::max(0.0, t_s - prev_t_s);
    return false;
  }
  if (!(t_s - since_s_ > cfg_.hold_s)) return false;
  stalled_ = true;
  if (stalls_ == 0) first_stall_s_ = t_s;
  ++stalls_;
  stalled_total_s_ += t_s - since_s_;
  return true;
}

void StallDetector::clear() {
  still_ = false;
  stalled_ = false;
}

}  // namespace host
}  // namespace omni
