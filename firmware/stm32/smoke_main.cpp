// Smoke application: proves the toolchain, the start-up code, the clock
// fall-back and the USART1 path under QEMU before the firmware core exists,
// and stays as a minimal bring-up image for a new board: it prints a banner
// with the clock it runs on, echoes every received byte, and prints one
// line per second from the SysTick count.
#include <cstdint>

#include "clock.hpp"
#include "regs.hpp"
#include "systick.hpp"
#include "usart1.hpp"
#include "wait.hpp"

namespace {
void writeHex(std::uint32_t v) {
  char s[11] = "0x00000000";
  for (int i = 0; i < 8; ++i) s[9 - i] = "0123456789abcdef"[(v >> (4 * i)) & 0xF];
  omni_fw::stm32::usart1WriteBlocking(s);
}
}  // namespace

int main() {
  using namespace omni_fw::stm32;
  const Clocks clocks = startClocks();
  usart1Init(clocks.pclk2_hz, 115200);
  systickStart(clocks.sysclk_hz, 1000);
  usart1WriteBlocking("omni_robot smoke: sysclk ");
  writeHex(clocks.sysclk_hz);
  usart1WriteBlocking(clocks.emulator ? " (emulator)" : (clocks.on_pll ? " (pll)" : " (hsi)"));
  usart1WriteBlocking(" faults ");
  writeHex(g_board_faults);
  usart1WriteBlocking("\r\n");
  std::uint32_t next_report_ms = 1000;
  for (;;) {
    std::uint8_t buf[32];
    const std::size_t n = usart1Read(buf, sizeof buf);
    if (n > 0) usart1Write(buf, n);
    if (systickMillis() >= next_report_ms) {
      next_report_ms += 1000;
      usart1WriteBlocking("tick ms ");
      writeHex(systickMillis());
      usart1WriteBlocking("\r\n");
    }
    if (!usart1PollTx()) __asm volatile("wfi");
  }
}
