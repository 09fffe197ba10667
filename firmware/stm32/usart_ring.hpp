/// @file usart_ring.hpp
/// @brief The receive side every interrupt-driven USART of this firmware
///        shares (USART1, the host link; USART2, the PIL plant link): a
///        power-of-two ring indexed by free-running counters (the ISR only
///        writes head, the main loop only tail: single producer, single
///        consumer), and the RXNE interrupt's register handling.
#pragma once

#include <cstddef>
#include <cstdint>

#include "regs.hpp"

namespace omni_fw {
namespace stm32 {

/// What one USART's receiver lost or flagged (cumulative).
struct UsartRxCounters {
  std::uint32_t overruns = 0;       ///< ORE: a byte arrived before the previous one was read
  std::uint32_t noise_framing = 0;  ///< NE/FE/PE on a received byte (byte kept; the CRC decides)
  std::uint32_t ring_full = 0;      ///< bytes dropped because the ring was full
};

template <std::uint32_t Size>
class UsartRxRing {
  static_assert((Size & (Size - 1)) == 0, "the ring is a power of two");

 public:
  /// Main loop: takes up to `capacity` bytes.
  std::size_t read(std::uint8_t* out, std::size_t capacity) {
    const std::uint32_t head = head_;
    std::size_t n = 0;
    std::uint32_t tail = tail_;
    while (tail != head && n < capacity) out[n++] = buf_[tail++ & (Size - 1)];
    tail_ = tail;
    return n;
  }

  /// The USART's interrupt: reading SR then DR clears RXNE and the error
  /// flags (RM0090 section 30.6.1); the byte goes into the ring.
  void onInterrupt(UsartRegs& u, volatile UsartRxCounters& c) {
    const std::uint32_t sr = u.SR;
    if ((sr & (usart_bits::kSrRxne | usart_bits::kSrOre)) == 0) return;
    const auto byte = static_cast<std::uint8_t>(u.DR);
    if ((sr & usart_bits::kSrOre) != 0) c.overruns = c.overruns + 1;
    if ((sr & (usart_bits::kSrFe | usart_bits::kSrNf | usart_bits::kSrPe)) != 0)
      c.noise_framing = c.noise_framing + 1;
    if ((sr & usart_bits::kSrRxne) == 0) return;
    const std::uint32_t head = head_;
    if (head - tail_ >= Size) {
      c.ring_full = c.ring_full + 1;
      return;
    }
    buf_[head & (Size - 1)] = byte;
    head_ = head + 1;
  }

 private:
  std::uint8_t buf_[Size]{};
  volatile std::uint32_t head_ = 0;  // written by the ISR
  volatile std::uint32_t tail_ = 0;  // written by the main loop, read by the ISR
};

}  // namespace stm32
}  // namespace omni_fw
