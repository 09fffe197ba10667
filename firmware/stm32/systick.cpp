#include "systick.hpp"

#include "regs.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
volatile std::uint32_t g_ticks = 0;
}

void systickStart(std::uint32_t sysclk_hz, std::uint32_t rate_hz) {
  SysTickRegs& s = systick();
  s.CTRL = 0;
  s.LOAD = sysclk_hz / rate_hz - 1;  // 24-bit: 167,999 at 168 MHz / 1 kHz
  s.VAL = 0;
  scbShpr3() = (scbShpr3() & 0x00FFFFFFu) |
               (2u << 28);  // below USART1 RX (1): bytes are never lost to the tick
  s.CTRL = (1u << 0) | (1u << 1) | (1u << 2);  // ENABLE, TICKINT, processor clock
}

std::uint32_t systickMillis() { return g_ticks; }

void delayMs(std::uint32_t ms) {
  const std::uint32_t start = g_ticks;
  // ~10 polls per microsecond at most: 20,000 polls per ms is a generous cap.
  for (std::uint32_t polls = 0; g_ticks - start < ms && polls < ms * 20000u; ++polls) {
  }
}

}  // namespace stm32
}  // namespace omni_fw

extern "C" void SysTick_Handler() { omni_fw::stm32::g_ticks = omni_fw::stm32::g_ticks + 1; }
