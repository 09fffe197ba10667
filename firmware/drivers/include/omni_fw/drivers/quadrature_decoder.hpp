/// @file quadrature_decoder.hpp
/// @brief Software quadrature decoding (x4) for an encoder without a timer:
///        called on every edge of A or B with both levels, it keeps a 16-bit
///        count. A transition where both lines changed at once means an edge
///        was missed (the interrupt came too late); it is counted, not guessed.
#pragma once

#include <cstdint>

namespace omni_fw {
namespace drivers {

class QuadratureDecoder {
 public:
  /// `a`, `b`: the current line levels. Returns the count (mod 2^16).
  std::uint16_t update(bool a, bool b) {
    // Gray-code step table indexed by (previous state << 2) | state, state = A << 1 | B:
    // 00 -> 10 -> 11 -> 01 -> 00 counts up (A leads B), the reverse counts down.
    static constexpr std::int8_t kStep[16] = {0, -1, 1, 2, 1, 0, 2, -1, -1, 2, 0, 1, 2, 1, -1, 0};
    const auto state = static_cast<std::uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u));
    const std::int8_t step = kStep[(state_ << 2) | state];
    state_ = state;
    if (step == 2) {
      ++missed_;
    } else {
      count_ = static_cast<std::uint16_t>(count_ + step);
    }
    return count_;
  }
  void reset(bool a, bool b) { state_ = static_cast<std::uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u)); }
  std::uint16_t count() const { return count_; }
  /// Transitions that skipped a state (an edge was missed; direction unknown).
  std::uint32_t missed() const { return missed_; }

 private:
  std::uint8_t state_ = 0;
  std::uint16_t count_ = 0;
  std::uint32_t missed_ = 0;
};

}  // namespace drivers
}  // namespace omni_fw
