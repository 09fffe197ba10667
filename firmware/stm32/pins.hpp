/// @file pins.hpp
/// @brief The board's pin map (STM32F405VG, LQFP100), the one place it is
///        written down in code; docs/firmware.md has the same table with
///        the wiring. Alternate-function numbers: STM32F405xx datasheet
///        (DS8626) Table 9.
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

struct Pin {
  char port;
  std::uint8_t pin;
  std::uint8_t af;  ///< alternate function, or 0 for a plain GPIO
};

// Motor encoders (paper order 1 FR, 2 RR, 3 RL, 4 FL), timer CH1/CH2 in encoder mode.
constexpr Pin kEnc1A{'A', 15, 1}, kEnc1B{'B', 3, 1};   // TIM2 (32-bit)
constexpr Pin kEnc2A{'B', 4, 2}, kEnc2B{'B', 5, 2};    // TIM3 (16-bit, extended in software)
constexpr Pin kEnc3A{'D', 12, 2}, kEnc3B{'D', 13, 2};  // TIM4 (16-bit, extended in software)
constexpr Pin kEnc4A{'A', 0, 2}, kEnc4B{'A', 1, 2};    // TIM5 (32-bit)
// Follower encoder 1: TIM1 CH1/CH2 in encoder mode (16-bit raw).
constexpr Pin kFol1A{'E', 9, 1}, kFol1B{'E', 11, 1};
// Followers 2 and 3: no encoder timer left; quadrature decoded in the EXTI
// interrupts of lines 0..3 (port D).
constexpr Pin kFol2A{'D', 0, 0}, kFol2B{'D', 1, 0}, kFol3A{'D', 2, 0}, kFol3B{'D', 3, 0};
// H-bridges: PWM on TIM8 CH1..CH4 (20 kHz), direction on PE0..PE3.
constexpr Pin kPwm[4] = {{'C', 6, 3}, {'C', 7, 3}, {'C', 8, 3}, {'C', 9, 3}};
constexpr Pin kDir[4] = {{'E', 0, 0}, {'E', 1, 0}, {'E', 2, 0}, {'E', 3, 0}};
// MPU-9250 on SPI1 (mode 3), chip select by GPIO.
constexpr Pin kSpiSck{'A', 5, 5}, kSpiMiso{'A', 6, 5}, kSpiMosi{'A', 7, 5}, kImuCs{'A', 4, 0};
// Host link and status LED.
constexpr Pin kUartTx{'A', 9, 7}, kUartRx{'A', 10, 7};
constexpr Pin kLed{'C', 13, 0};

}  // namespace stm32
}  // namespace omni_fw
