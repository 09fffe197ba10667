/// @file hbridge.hpp
/// @brief Motor command -> PWM compare value + direction pin for one 24 V
///        H-bridge (sign/magnitude drive: the PWM sets |duty|, a GPIO the
///        direction).
#pragma once

#include <cmath>
#include <cstdint>

namespace omni_fw {
namespace drivers {

struct HBridgeConfig {
  std::uint32_t period_counts = 0;  ///< timer counts per PWM period (ARR + 1)
  /// |duty| below this is output as 0: pulses shorter than the driver's
  /// minimum on-time only heat it, and the sign would chatter around zero.
  float dead_band = 0.0f;
  float max_duty = 1.0f;  ///< |duty| is clamped to this (bootstrap drivers need < 1)

  /// Checked once (static_assert on the board's constexpr configuration;
  /// the host tests check the rejected cases).
  constexpr bool valid() const {
    return period_counts >= 2 && period_counts <= 65536 && dead_band >= 0.0f &&
           max_duty > dead_band && max_duty <= 1.0f;
  }
};

struct HBridgeOutput {
  std::uint32_t compare = 0;  ///< CCR value: high for `compare` of `period_counts` counts
  bool reverse = false;       ///< direction pin level (false = rolling direction positive)
  bool clamped = false;       ///< the command exceeded max_duty (or was not finite)
};

/// Maps a duty in [-1, 1] (sign = direction). Non-finite -> 0 and clamped.
inline HBridgeOutput mapDuty(float duty, const HBridgeConfig& cfg) {
  HBridgeOutput out;
  if (!std::isfinite(duty)) {
    out.clamped = true;
    return out;
  }
  out.reverse = duty < 0.0f;
  float magnitude = std::fabs(duty);
  if (magnitude > cfg.max_duty) {
    magnitude = cfg.max_duty;
    out.clamped = true;
  }
  if (magnitude < cfg.dead_band) {
    out.reverse = false;
    return out;
  }
  const float counts = magnitude * static_cast<float>(cfg.period_counts);
  // counts >= 0, so +0.5 then truncation rounds to nearest without a libm call.
  // NOLINTNEXTLINE(bugprone-incorrect-roundings)
  out.compare = static_cast<std::uint32_t>(counts + 0.5f);
  return out;
}

/// Motor voltage [V] -> duty for a supply of `supply_v` volts.
inline float dutyFromVoltage(float volts, float supply_v) { return volts / supply_v; }

}  // namespace drivers
}  // namespace omni_fw
