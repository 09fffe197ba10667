/// @file gpio.hpp
/// @brief Pin set-up (RM0090 section 8.4). The port's clock must be on
///        (gpioEnableClocks).
#pragma once

#include "pins.hpp"
#include "regs.hpp"

namespace omni_fw {
namespace stm32 {

/// Clocks of ports A..E (RCC_AHB1ENR bits 0..4).
inline void gpioEnableClocks() { rcc().AHB1ENR = rcc().AHB1ENR | 0x1Fu; }

inline void pinAlternate(const Pin& p) {
  GpioRegs& g = gpio(p.port);
  const unsigned s2 = 2u * p.pin, s4 = 4u * (p.pin % 8u);
  g.AFR[p.pin / 8u] =
      (g.AFR[p.pin / 8u] & ~(0xFu << s4)) | (static_cast<std::uint32_t>(p.af) << s4);
  g.MODER = (g.MODER & ~(3u << s2)) | (2u << s2);
}

inline void pinOutput(const Pin& p, bool level) {
  GpioRegs& g = gpio(p.port);
  g.BSRR = level ? (1u << p.pin) : (1u << (p.pin + 16u));
  g.MODER = (g.MODER & ~(3u << (2u * p.pin))) | (1u << (2u * p.pin));
}

inline void pinWrite(const Pin& p, bool level) {
  gpio(p.port).BSRR = level ? (1u << p.pin) : (1u << (p.pin + 16u));
}

}  // namespace stm32
}  // namespace omni_fw
