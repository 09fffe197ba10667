// The master microcontroller's firmware: the portable core (omni_fw::Firmware,
// firmware/core) on the STM32F405 board HAL. SysTick counts 1 ms ticks; the
// main loop runs Firmware::tick() once per tick (catching up on a late one),
// Firmware::poll() after it (the tick's frames, then the received bytes:
// tick() itself encodes no frame), and drains the UART by polling
// TXE (QEMU's netduinoplus2 never raises the TXE interrupt).
#include <cstdint>

#include "board_hal.hpp"
#include "boot_id.hpp"
#include "clock.hpp"
#include "iwdg.hpp"
#include "omni_fw/config.hpp"
#include "omni_fw/firmware.hpp"
#include "systick.hpp"
#include "usart1.hpp"
#include "wait.hpp"

namespace {
constexpr std::uint32_t kTickHz = 1000;
constexpr std::uint32_t kBaud = 115200;
/// A late main loop runs the missed ticks back to back, up to this many;
/// beyond that they are dropped and kFaultTickOverrun is raised.
constexpr std::uint32_t kMaxCatchUpTicks = 5;

inline void sleepUntilInterrupt(std::uint32_t ticks_done) {
  // Masked check-then-WFI: an interrupt arriving between the check and the
  // WFI still wakes it (PM0214 section 2.5.2), so no tick is slept through.
  __asm volatile("cpsid i" ::: "memory");
  if (omni_fw::stm32::systickMillis() == ticks_done && !omni_fw::stm32::usart1PollTx())
    __asm volatile("wfi");
  __asm volatile("cpsie i" ::: "memory");
}
}  // namespace

int main() {
  using namespace omni_fw::stm32;
  const Clocks clocks = startClocks();
  if (lastResetWasWatchdog()) raiseFault(kFaultIwdgReset);
  systickStart(clocks.sysclk_hz, kTickHz);
  usart1Init(clocks.pclk2_hz, kBaud);

  static BoardHal hal(clocks);
  hal.init();
  omni_fw::Config config;
  config.boot_id = makeBootId(clocks.emulator);
  config.tick_period_us = 1000000u / kTickHz;
  static omni_fw::Firmware firmware(hal, config);

  std::uint32_t ticks_done = systickMillis();
  for (;;) {
    const std::uint32_t behind = systickMillis() - ticks_done;
    if (behind > kMaxCatchUpTicks) {
      raiseFault(kFaultTickOverrun);
      firmware.noteMissedTicks(behind - kMaxCatchUpTicks);
      ticks_done += behind - kMaxCatchUpTicks;
    }
    if (systickMillis() != ticks_done) {
      firmware.tick();
      ++ticks_done;
    }
    firmware.poll();
    sleepUntilInterrupt(ticks_done);
  }
}
