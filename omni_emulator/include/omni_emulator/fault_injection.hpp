/// @file fault_injection.hpp
/// @brief The faults the emulator injects into its serial line: bytes dropped
///        or with one bit flipped (ByteFaults, per byte, in the directions
///        asked for), and the scheduled events at given plant times
///        (FaultSchedule: a silent MCU, an MCU reset, an unplugged device).
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>

#include "omni_emulator/options.hpp"

namespace omni {
namespace sim {

/// --drop, --corrupt and --fault-dir, drawn from the emulator's seed.
class ByteFaults {
 public:
  explicit ByteFaults(const EmulatorOptions& o);

  /// Applies the faults to one byte going MCU->host (`tx`) or host->MCU.
  /// Returns false when the byte is dropped; may flip one of its bits.
  bool injure(std::uint8_t& byte, bool tx);
  /// Copies `in` to `out` (at most `capacity` bytes) through injure(); returns
  /// the bytes kept.
  std::size_t filter(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                     std::size_t capacity, bool tx);

 private:
  bool appliesTo(bool tx) const;

  double drop_rate_, corrupt_rate_;
  bool tx_, rx_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
};

/// What happens at one telemetry period.
struct FaultEvents {
  bool silence_starts = false;
  bool silence_ends = false;
  bool reset = false;
  bool unplug = false;
};

/// --silence-at/-ms, --reset-at and --unplug-at, on the emulator's telemetry
/// periods: an event is due at the period nearest its plant time (the
/// first, for times before it).
class FaultSchedule {
 public:
  FaultSchedule(const EmulatorOptions& o, double period_s);

  /// The events of period `tick` (plant time tick * period_s); call once per
  /// period, in order.
  FaultEvents at(std::uint64_t tick);
  /// The MCU does not transmit (and, with --silence-rx, does not listen).
  bool silent() const { return silent_; }

 private:
  bool due(double at_s, std::uint64_t tick) const;

  EmulatorOptions o_;
  double period_s_;
  double silent_until_s_ = -1.0;
  bool silent_ = false;
};

}  // namespace sim
}  // namespace omni
