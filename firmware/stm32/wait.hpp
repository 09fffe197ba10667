/// @file wait.hpp
/// @brief Every wait on a hardware flag in this firmware goes through
///        waitFor(): a bounded number of polls, then a fault bit and carry on.
///        Start-up must not hang on a peripheral that is absent, broken or,
///        under QEMU, not emulated (RCC reads 0 there).
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

/// Board faults, latched (reported by the board HAL; see board_hal.hpp).
enum BoardFault : std::uint32_t {
  kFaultHseTimeout = 1u << 0,      ///< the 8 MHz crystal did not start: running on the 16 MHz HSI
  kFaultPllTimeout = 1u << 1,      ///< the PLL did not lock / was not selected: running on the HSI
  kFaultLsiTimeout = 1u << 2,      ///< the IWDG's LSI oscillator did not start
  kFaultIwdgTimeout = 1u << 3,     ///< IWDG prescaler/reload update did not complete
  kFaultUsartTxTimeout = 1u << 4,  ///< USART1 TXE did not come (byte dropped)
  kFaultSpiTimeout = 1u << 5,      ///< SPI1 TXE/RXNE did not come (transfer abandoned)
  kFaultImu = 1u << 6,             ///< MPU-9250 absent or not answering (see Mpu9250::status())
  kFaultIwdgReset = 1u << 7,       ///< the last reset was caused by the IWDG
  kFaultTickOverrun = 1u << 8,     ///< a 1 kHz tick was missed (the loop ran late)
  kFaultRngTimeout = 1u << 9,      ///< the RNG gave no number (boot_id from the reset counter only)
};

/// Latched fault bits since boot.
extern volatile std::uint32_t g_board_faults;

inline void raiseFault(BoardFault f) { g_board_faults = g_board_faults | f; }

/// Polls `done()` up to `max_polls` times. Returns true when it became true;
/// otherwise raises `fault` and returns false. Each poll is one volatile
/// register read (a few cycles), so the bound is a time bound whatever the
/// clock: 100,000 polls are ~6 ms at 16 MHz, ~0.6 ms at 168 MHz.
template <class Done>
inline bool waitFor(Done&& done, std::uint32_t max_polls, BoardFault fault) {
  for (std::uint32_t i = 0; i < max_polls; ++i) {
    if (done()) return true;
  }
  raiseFault(fault);
  return false;
}

}  // namespace stm32
}  // namespace omni_fw
