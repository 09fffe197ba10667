#include "omni_fw/runaway_detector.hpp"

#include <cmath>

namespace omni_fw {

void RunawayDetector::configure(const Config& c) {
  over_speed_rad_s_ = kOverSpeedFactor * c.max_wheel_speed_rad_s;
  wrong_way_rad_s_ = kWrongWayFraction * c.max_wheel_speed_rad_s;
  if (wrong_way_rad_s_ < c.at_rest_rad_s) wrong_way_rad_s_ = c.at_rest_rad_s;
  const std::uint32_t tick_us = c.tick_period_us > 0 ? c.tick_period_us : 1000u;
  // Whole ticks, rounded up: "more than 50 ms" is never shortened.
  persist_ticks_ = (kPersistMs * 1000u + tick_us - 1u) / tick_us;
  grace_ticks_ = (kStopGraceMs * 1000u + tick_us - 1u) / tick_us;
  reset();
}

void RunawayDetector::reset() {
  out_ticks_ = {};
  idle_ticks_ = {};
  latched_ = 0;
}

std::uint8_t RunawayDetector::update(int wheel, Real setpoint, Real measured, bool driven) {
  const auto i = static_cast<std::size_t>(wheel);
  const bool idle = setpoint == Real(0) || !driven;
  if (!idle) {
    idle_ticks_[i] = 0;
  } else if (idle_ticks_[i] < grace_ticks_) {
    ++idle_ticks_[i];
  }
  const Real speed = std::abs(measured);
  const bool over_speed = speed > over_speed_rad_s_;
  const bool wrong_way = !idle && (setpoint > Real(0) ? -measured : measured) > wrong_way_rad_s_;
  const bool unbidden = idle && idle_ticks_[i] >= grace_ticks_ && speed > wrong_way_rad_s_;
  if (!(over_speed || wrong_way || unbidden)) {
    out_ticks_[i] = 0;
    return latched_;
  }
  if (++out_ticks_[i] > persist_ticks_) latched_ = static_cast<std::uint8_t>(latched_ | (1u << i));
  return latched_;
}

}  // namespace omni_fw
