/// @file encoder.hpp
/// @brief Incremental encoder counters with wrap-around (any width up to 32
///        bits; 16- and 32-bit are the usual microcontroller timers).
#pragma once

#include <cstdint>
#include <string>

#include "omni_core/angles.hpp"
#include "omni_core/validation.hpp"

namespace omni {

/// Signed difference now - previous of two raw counter readings of a counter
/// that wraps at 2^bits, assuming |true delta| < 2^(bits-1) between readings.
/// Two's-complement arithmetic on the low `bits` bits, then sign extension.
inline std::int64_t wrappedCountDelta(std::uint32_t now, std::uint32_t previous, int bits) {
  const std::uint64_t modulus = std::uint64_t{1} << bits;
  const std::uint64_t mask = modulus - 1;
  std::uint64_t d = (static_cast<std::uint64_t>(now) - static_cast<std::uint64_t>(previous)) & mask;
  if (d >= (modulus >> 1)) return static_cast<std::int64_t>(d) - static_cast<std::int64_t>(modulus);
  return static_cast<std::int64_t>(d);
}

/// Tracks one encoder: turns raw counter readings into increments in counts
/// and radians of the encoder shaft. The first reading only initialises.
class EncoderTracker {
 public:
  EncoderTracker(double counts_per_rev, int counter_bits, const std::string& name = "encoder")
      : counts_per_rev_(counts_per_rev), bits_(counter_bits) {
    requirePositive(name + ".counts_per_rev", counts_per_rev);
    requireInRange(name + ".counter_bits", counter_bits, 2, Bound::kClosed, 32, Bound::kClosed);
  }

  /// Feeds one raw reading; returns the increment in counts since the last one
  /// (0 for the first reading).
  std::int64_t update(std::uint32_t raw) {
    std::int64_t delta = 0;
    if (initialized_) delta = wrappedCountDelta(raw, last_raw_, bits_);
    last_raw_ = raw;
    initialized_ = true;
    total_counts_ += delta;
    return delta;
  }

  /// Counts to shaft angle [rad].
  double countsToRad(std::int64_t counts) const {
    return static_cast<double>(counts) * (kTwoPi / counts_per_rev_);
  }

  /// Forgets the last reading (the next update() re-initialises, no jump).
  void reset() { initialized_ = false; }
  bool initialized() const { return initialized_; }
  /// Accumulated counts since construction (unwrapped, 64-bit).
  std::int64_t totalCounts() const { return total_counts_; }
  double countsPerRev() const { return counts_per_rev_; }
  int counterBits() const { return bits_; }

 private:
  double counts_per_rev_;
  int bits_;
  std::uint32_t last_raw_ = 0;
  bool initialized_ = false;
  std::int64_t total_counts_ = 0;
};

}  // namespace omni
