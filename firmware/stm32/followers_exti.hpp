/// @file followers_exti.hpp
/// @brief Followers 2 and 3: quadrature decoded in software from the EXTI
///        interrupts of PD0..PD3 (both edges), because the F405's six
///        encoder-capable timers are taken (four motors, follower 1, PWM).
///        At 2,000 counts/rev on a 50 mm wheel and 1 m/s that is ~13 k
///        interrupts/s per follower, ~40 cycles each: ~0.6 % of the MCU.
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

void followersExtiInit();
/// 16-bit count of follower 2 (`which` 0) or 3 (`which` 1).
std::uint16_t followerExtiCount(int which);
/// Transitions that skipped a state on either follower (edges missed).
std::uint32_t followerExtiMissed();

}  // namespace stm32
}  // namespace omni_fw
