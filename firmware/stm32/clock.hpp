/// @file clock.hpp
/// @brief System clock start-up: 8 MHz HSE -> PLL -> 168 MHz (APB1 42 MHz,
///        APB2 84 MHz), with time-outs. If the crystal or the PLL does not
///        come up, the MCU stays on the 16 MHz HSI and says so.
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

struct Clocks {
  std::uint32_t sysclk_hz = 16000000;  ///< core and SysTick clock
  std::uint32_t pclk1_hz = 16000000;   ///< APB1 (TIM2..5 run at 2x when the prescaler is > 1)
  std::uint32_t pclk2_hz = 16000000;   ///< APB2 (USART1, SPI1, TIM1/8)
  bool on_pll = false;
  /// RCC read back all zero: no silicon reads that (HSIRDY is set while the
  /// core runs on the HSI), so this is an emulator (QEMU's netduinoplus2
  /// leaves RCC unimplemented and clocks its core at 168 MHz).
  bool emulator = false;
};

/// Starts the clocks (RM0090 section 7.2: HSE, PLL, then the flash wait
/// states before switching SYSCLK). Never hangs; faults in g_board_faults.
Clocks startClocks();

}  // namespace stm32
}  // namespace omni_fw
