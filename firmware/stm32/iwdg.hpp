/// @file iwdg.hpp
/// @brief Independent watchdog (RM0090 section 21): resets the MCU when the
///        1 kHz tick stops kicking it. Not emulated by QEMU (writes ignored).
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

/// Starts the LSI and the IWDG with a ~50 ms time-out (LSI 32 kHz / 4,
/// reload 400; the LSI's 17-47 kHz spread gives 34-94 ms). Once started it
/// cannot be stopped.
void iwdgStart();
inline void iwdgKick() { *reinterpret_cast<volatile std::uint32_t*>(0x40003000) = 0xAAAA; }
/// True when the previous reset came from the IWDG (then clears the flags).
bool lastResetWasWatchdog();

}  // namespace stm32
}  // namespace omni_fw
