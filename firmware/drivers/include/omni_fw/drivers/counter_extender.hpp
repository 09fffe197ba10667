/// @file counter_extender.hpp
/// @brief Extends a 16-bit hardware timer count (TIM3/TIM4 in encoder mode)
///        to the protocol's 32-bit motor counter, across timer wrap.
///
/// The 16-bit difference between two reads, taken as signed, is the motion
/// since the previous read as long as that motion is below 2^15 counts. The
/// firmware reads every encoder at 1 kHz, so the limit is 32.8 M counts/s,
/// thousands of times any PG45 wheel speed. The 32-bit result itself wraps
/// modulo 2^32, as the protocol says (the host unwraps it).
#pragma once

#include <cstdint>

namespace omni_fw {
namespace drivers {

class CounterExtender16 {
 public:
  /// `first_raw` is the timer's count at start-up; the extended count starts at 0.
  explicit CounterExtender16(std::uint16_t first_raw = 0) : last_raw_(first_raw) {}

  /// Feeds the current 16-bit count; returns the extended count (mod 2^32).
  std::uint32_t update(std::uint16_t raw) {
    const auto delta = static_cast<std::int16_t>(static_cast<std::uint16_t>(raw - last_raw_));
    last_raw_ = raw;
    extended_ += static_cast<std::uint32_t>(static_cast<std::int32_t>(delta));
    return extended_;
  }
  std::uint32_t value() const { return extended_; }

 private:
  std::uint16_t last_raw_;
  std::uint32_t extended_ = 0;
};

}  // namespace drivers
}  // namespace omni_fw
