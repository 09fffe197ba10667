/// @file systick.hpp
/// @brief The 1 kHz tick: SysTick on the processor clock (PM0214 section 4.5).
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

/// Starts SysTick at `rate_hz` from the core clock `sysclk_hz`, with its
/// interrupt (the handler counts ticks; the main loop runs the work).
void systickStart(std::uint32_t sysclk_hz, std::uint32_t rate_hz);
/// Ticks since systickStart (wraps after 49 days at 1 kHz).
std::uint32_t systickMillis();
/// Busy-waits `ms` ticks; bounded by a poll count too, so that it returns
/// even when SysTick does not run.
void delayMs(std::uint32_t ms);

}  // namespace stm32
}  // namespace omni_fw
