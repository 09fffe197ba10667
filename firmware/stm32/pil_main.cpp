// The processor-in-the-loop image (omni_firmware_pil.elf): the release
// image's core, start-up, clocks, SysTick, USART1 host link and fault
// handling, with the board's sensors and actuators replaced by a plant on
// USART2 (pil_board_hal.hpp; docs/firmware.md "Processor in the loop").
// Lock-step: tick n runs when the plant's sensors for tick n are in, and its
// duties go back stamped with n. While it waits, the main loop serves the
// host link and sleeps in WFI (USART1/USART2/SysTick interrupts wake it).
// Until the plant answers, the boot PLANT_DUTIES (tick 0) is repeated every
// 100 ms of SysTick time. The plant's answer carries robot.yaml's wheel-loop
// settings (PLANT_CONFIG); an invalid set leaves the core's motors off
// (Firmware's own validate(), PLANT_FAULT), as any bad configuration.
#include <cstdint>

#include "boot_id.hpp"
#include "clock.hpp"
#include "iwdg.hpp"
#include "omni_fw/config.hpp"
#include "omni_fw/firmware.hpp"
#include "pil_board_hal.hpp"
#include "systick.hpp"
#include "usart1.hpp"
#include "usart2.hpp"
#include "wait.hpp"

namespace {
constexpr std::uint32_t kTickHz = 1000;
constexpr std::uint32_t kBaud = 115200;
/// The plant link's nominal rate: QEMU does not pace its UARTs (a byte goes
/// as soon as the other side takes it), so this only sets BRR; 2 Mbit/s
/// (APB1 42 MHz / 16 / 1.3125) would carry the 75 bytes of a tick's exchange
/// in 0.4 ms on silicon.
constexpr std::uint32_t kPlantBaud = 2000000;
constexpr std::uint32_t kRepeatMs = 100;

inline void sleepUntilInterrupt(omni_fw::stm32::PilBoardHal& hal, std::uint32_t next_tick) {
  __asm volatile("cpsid i" ::: "memory");
  if (!hal.sensorsReadyFor(next_tick) && !omni_fw::stm32::usart1PollTx()) __asm volatile("wfi");
  __asm volatile("cpsie i" ::: "memory");
}
}  // namespace

int main() {
  using namespace omni_fw::stm32;
  const Clocks clocks = startClocks();
  if (lastResetWasWatchdog()) raiseFault(kFaultIwdgReset);
  systickStart(clocks.sysclk_hz, kTickHz);
  usart1Init(clocks.pclk2_hz, kBaud);
  usart2Init(clocks.pclk1_hz, kPlantBaud);

  static PilBoardHal hal;
  // The core takes its counter bases at boot: from the plant's first frame.
  std::uint32_t asked_at = systickMillis();
  hal.sendDuties(0);
  while (!hal.sensorsReadyFor(1)) {
    if (systickMillis() - asked_at >= kRepeatMs) {
      asked_at = systickMillis();
      hal.sendDuties(0);
    }
    sleepUntilInterrupt(hal, 1);
  }
  omni_fw::Config config;
  if (hal.haveConfig()) {  // robot.yaml's loops, as the SITL emulator runs them
    config.kp_v_per_rad_s = hal.plantConfig().kp_v_per_rad_s;
    config.ti_s = hal.plantConfig().ti_s;
    config.td_s = hal.plantConfig().td_s;
    config.derivative_filter_tau_s = hal.plantConfig().derivative_filter_tau_s;
    config.max_wheel_speed_rad_s = hal.plantConfig().max_wheel_speed_rad_s;
  }
  config.boot_id = makeBootId(clocks.emulator);
  config.tick_period_us = 1000000u / kTickHz;
  static omni_fw::Firmware firmware(hal, config);

  for (;;) {
    const auto next = static_cast<std::uint32_t>(firmware.ticks() + 1u);
    if (hal.sensorsReadyFor(next)) {
      firmware.tick();
      hal.sendDuties(next);
    }
    firmware.poll();
    sleepUntilInterrupt(hal, static_cast<std::uint32_t>(firmware.ticks() + 1u));
  }
}
