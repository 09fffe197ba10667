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
  idle_grace_ticks_ = (kIdleGraceMs * 1000u + tick_us - 1u) / tick_us;
  stop_grace_ticks_ = (kStopGraceMs * 1000u + tick_us - 1u) / tick_us;
  at_rest_rad_s_ = c.at_rest_rad_s;
  reset();
}

void RunawayDetector::reset() {
  out_ticks_ = {};
  idle_ticks_ = {};
  stop_ticks_ = {};
  latched_ = 0;
}

namespace {

/// Counts consecutive ticks of `on` up to `cap` (no wrap).
void countWhile(bool on, std::uint32_t cap, std::uint32_t& ticks) {
  if (!on) {
    ticks = 0;
  } else if (ticks < cap) {
    ++ticks;
  }
}

}  // namespace

std::uint8_t RunawayDetector::update(int wheel, Real setpoint, Real measured, bool stop) {
  const auto i = static_cast<std::size_t>(wheel);
  const bool idle = setpoint == Real(0) || stop;
  countWhile(idle, idle_grace_ticks_, idle_ticks_[i]);
  countWhile(stop, stop_grace_ticks_, stop_ticks_[i]);
  const Real speed = std::abs(measured);
  const bool over_speed = speed > over_speed_rad_s_;
  const bool wrong_way = !idle && (setpoint > Real(0) ? -measured : measured) > wrong_way_rad_s_;
  const bool unbidden = idle_ticks_[i] >= idle_grace_ticks_ && speed > wrong_way_rad_s_;
  const bool not_stopping = stop_ticks_[i] >= stop_grace_ticks_ && speed > at_rest_rad_s_;
  if (!(over_speed || wrong_way || unbidden || not_stopping)) {
    out_ticks_[i] = 0;
    return latched_;
  }
  if (++out_ticks_[i] > persist_ticks_) latched_ = static_cast<std::uint8_t>(latched_ | (1u << i));
  return latched_;
}

}  // namespace omni_fw
