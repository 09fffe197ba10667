/// @file usart2.hpp
/// @brief USART2, the plant link of the processor-in-the-loop image (PA2 TX,
///        PA3 RX, AF7; QEMU's netduinoplus2 maps its second -serial to it,
///        at 0x40004400). Receive: the RXNE interrupt into a ring (the same
///        single-producer/single-consumer scheme as USART1's); transmit:
///        bounded TXE polling per byte (QEMU's USART sends at once; the link
///        exists only in the emulator). Not used by the release image.
#pragma once

#include <cstddef>
#include <cstdint>

namespace omni_fw {
namespace stm32 {

/// Configures USART2 for `baud` from the APB1 clock and enables its RX interrupt.
void usart2Init(std::uint32_t pclk1_hz, std::uint32_t baud);
/// Takes up to `capacity` received bytes out of the RX ring.
std::size_t usart2Read(std::uint8_t* out, std::size_t capacity);
/// Sends `size` bytes (bounded wait per byte; a byte whose TXE never comes
/// raises kFaultUsartTxTimeout and the rest are dropped). Returns bytes sent.
std::size_t usart2Write(const std::uint8_t* data, std::size_t size);
/// Bytes lost since boot: RX ring full or overrun.
std::uint32_t usart2RxLost();

}  // namespace stm32
}  // namespace omni_fw
