#include "followers_exti.hpp"

#include "gpio.hpp"
#include "omni_fw/drivers/quadrature_decoder.hpp"
#include "pins.hpp"
#include "regs.hpp"

#include <initializer_list>

namespace omni_fw {
namespace stm32 {

namespace {
drivers::QuadratureDecoder g_decoder[2];
volatile std::uint16_t g_count[2] = {0, 0};  // read by the tick, written by the ISRs

void pinInputPullUp(const Pin& p) {
  GpioRegs& g = gpio(p.port);
  g.MODER = g.MODER & ~(3u << (2u * p.pin));
  g.PUPDR = (g.PUPDR & ~(3u << (2u * p.pin))) | (1u << (2u * p.pin));
}

/// Both EXTI lines of a follower share this: read both levels, step the decoder.
inline void onEdge(int which, std::uint32_t lines) {
  exti().PR = lines;  // clear first: an edge during the read is not lost
  const std::uint32_t idr = gpio('D').IDR;
  const unsigned a_pin = which == 0 ? kFol2A.pin : kFol3A.pin;
  g_count[which] = g_decoder[which].update((idr >> a_pin) & 1u, (idr >> (a_pin + 1u)) & 1u);
}
}  // namespace

void followersExtiInit() {
  for (const Pin& p : {kFol2A, kFol2B, kFol3A, kFol3B}) pinInputPullUp(p);
  rcc().APB2ENR = rcc().APB2ENR | kApb2SyscfgEn;
  syscfg().EXTICR[0] = 0x3333u;  // EXTI0..3 <- port D
  const std::uint32_t idr = gpio('D').IDR;
  g_decoder[0].reset(idr & 1u, (idr >> 1) & 1u);
  g_decoder[1].reset((idr >> 2) & 1u, (idr >> 3) & 1u);
  ExtiRegs& e = exti();
  e.RTSR = e.RTSR | 0xFu;
  e.FTSR = e.FTSR | 0xFu;
  e.PR = 0xFu;
  e.IMR = e.IMR | 0xFu;
  // Above the USART (1) and SysTick (2): an edge must be decoded before the next.
  for (unsigned irq : {kIrqExti0, kIrqExti1, kIrqExti2, kIrqExti3}) nvicEnable(irq, 0);
}

std::uint16_t followerExtiCount(int which) { return g_count[which & 1]; }

std::uint32_t followerExtiMissed() { return g_decoder[0].missed() + g_decoder[1].missed(); }

}  // namespace stm32
}  // namespace omni_fw

extern "C" void EXTI0_IRQHandler() { omni_fw::stm32::onEdge(0, 1u << 0); }
extern "C" void EXTI1_IRQHandler() { omni_fw::stm32::onEdge(0, 1u << 1); }
extern "C" void EXTI2_IRQHandler() { omni_fw::stm32::onEdge(1, 1u << 2); }
extern "C" void EXTI3_IRQHandler() { omni_fw::stm32::onEdge(1, 1u << 3); }
