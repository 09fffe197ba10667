/// @file usart1.hpp
/// @brief USART1 to the host, 8N1 (PA9 TX, PA10 RX, AF7). Receive: RXNE
///        interrupt into a ring buffer. Transmit: a ring buffer drained by
///        polling TXE from the main loop, because QEMU's netduinoplus2 never
///        raises the TXE interrupt (measured; RM0090 section 30.6.4 TXEIE).
#pragma once

#include <cstddef>
#include <cstdint>

namespace omni_fw {
namespace stm32 {

struct UsartCounters {
  std::uint32_t rx_overruns = 0;       ///< ORE: a byte arrived before the previous one was read
  std::uint32_t rx_noise_framing = 0;  ///< NE/FE/PE on a received byte (byte kept; the CRC decides)
  std::uint32_t rx_ring_full = 0;      ///< bytes dropped because the RX ring was full
  std::uint32_t tx_ring_full = 0;      ///< writes refused because the TX ring was full
};

/// Configures USART1 for `baud` from the APB2 clock and enables RX interrupts.
void usart1Init(std::uint32_t pclk2_hz, std::uint32_t baud);
/// Takes up to `capacity` received bytes out of the RX ring.
std::size_t usart1Read(std::uint8_t* out, std::size_t capacity);
/// Queues as many of `size` bytes as the TX ring has room for; returns how
/// many (the caller keeps and re-offers the rest, as Hal::uartWrite says).
std::size_t usart1Write(const std::uint8_t* data, std::size_t size);
/// Moves bytes from the TX ring to the data register while TXE is set. Never
/// waits. Returns true while bytes remain queued.
bool usart1PollTx();
/// Blocking write for start-up messages (bounded wait per byte).
void usart1WriteBlocking(const char* text);
UsartCounters usart1Counters();

}  // namespace stm32
}  // namespace omni_fw
