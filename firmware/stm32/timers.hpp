/// @file timers.hpp
/// @brief Quadrature encoder inputs (TIM2..TIM5 for the motors, TIM1 for
///        follower 1, encoder mode 3: RM0090 sections 17.3.16 and 18.3.12)
///        and the H-bridge PWM (TIM8 CH1..CH4, edge-aligned PWM mode 1, 20 kHz:
///        RM0090 section 17.3.10).
#pragma once

#include <cstdint>

#include "clock.hpp"
#include "omni_fw/drivers/hbridge.hpp"

namespace omni_fw {
namespace stm32 {

constexpr std::uint32_t kPwmFrequencyHz =
    20000;  ///< above hearing, within the H-bridges' switching limit

/// Encoder timers and their pins; counters start at 0.
void encodersInit();
/// Raw count of motor encoder `wheel` (0..3): TIM2/TIM5 32-bit, TIM3/TIM4 16-bit.
std::uint32_t motorTimerCount(int wheel);
/// Raw 16-bit count of follower encoder 1 (TIM1).
std::uint16_t follower1TimerCount();

/// TIM8 PWM and the direction pins, all outputs off. Returns the H-bridge
/// configuration for the actual timer clock (8,400 counts per period at 168 MHz).
drivers::HBridgeConfig pwmInit(const Clocks& clocks);
/// Sets one channel's compare value and direction pin.
void pwmSet(int wheel, const drivers::HBridgeOutput& out);

}  // namespace stm32
}  // namespace omni_fw
