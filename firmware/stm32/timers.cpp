#include "timers.hpp"

#include <initializer_list>

#include "gpio.hpp"
#include "pins.hpp"
#include "regs.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
TimRegs& motorTimer(int wheel) {
  switch (wheel) {
    case 0:
      return tim2();
    case 1:
      return tim3();
    case 2:
      return tim4();
    default:
      return tim5();
  }
}

void encoderMode(TimRegs& t, std::uint32_t arr) {
  using namespace tim_bits;
  t.CR1 = 0;
  t.SMCR = 0;
  // TI1/TI2 inputs with a digital filter of 8 samples at f_CK_INT (IC1F = IC2F = 0011):
  // rejects glitches shorter than ~50 ns at 168 MHz, far below an edge period.
  t.CCMR1 = kCcmr1Ti1Ti2Inputs | (3u << 4) | (3u << 12);
  t.CCER = 0;  // rising polarity on both: non-inverted count direction
  t.PSC = 0;
  t.ARR = arr;
  t.EGR = kEgrUg;
  t.CNT = 0;
  t.SMCR = kSmcrEncoderMode3;
  t.CR1 = kCr1Cen;
}
}  // namespace

void encodersInit() {
  using namespace rcc_bits;
  rcc().APB1ENR = rcc().APB1ENR | kApb1Tim2 | kApb1Tim3 | kApb1Tim4 | kApb1Tim5;
  rcc().APB2ENR = rcc().APB2ENR | kApb2Tim1;
  for (const Pin& p :
       {kEnc1A, kEnc1B, kEnc2A, kEnc2B, kEnc3A, kEnc3B, kEnc4A, kEnc4B, kFol1A, kFol1B})
    pinAlternate(p);
  encoderMode(tim2(), 0xFFFFFFFFu);
  encoderMode(tim3(), 0xFFFFu);
  encoderMode(tim4(), 0xFFFFu);
  encoderMode(tim5(), 0xFFFFFFFFu);
  encoderMode(tim1(), 0xFFFFu);
}

std::uint32_t motorTimerCount(int wheel) { return motorTimer(wheel).CNT; }

std::uint16_t follower1TimerCount() { return static_cast<std::uint16_t>(tim1().CNT); }

drivers::HBridgeConfig pwmInit(const Clocks& clocks) {
  using namespace tim_bits;
  rcc().APB2ENR = rcc().APB2ENR | rcc_bits::kApb2Tim8;
  for (int i = 0; i < 4; ++i) {
    pinOutput(kDir[i], false);
    pinAlternate(kPwm[i]);
  }
  // APB2 timers run at 2 x PCLK2 when the APB2 prescaler is > 1 (RM0090 section 7.2, Figure 21).
  const std::uint32_t timer_clock_hz = clocks.on_pll ? 2u * clocks.pclk2_hz : clocks.pclk2_hz;
  drivers::HBridgeConfig cfg;
  cfg.period_counts = timer_clock_hz / kPwmFrequencyHz;
  cfg.dead_band =
      0.01f;  // pulses below 1 % (0.5 us at 20 kHz) are shorter than a driver's switching time
  cfg.max_duty = 0.98f;  // bootstrap-charged high sides need some off time every period
  TimRegs& t = tim8();
  t.CR1 = 0;
  t.PSC = 0;
  t.ARR = cfg.period_counts - 1;
  for (auto& c : t.CCR) c = 0;
  t.CCMR1 = kCcmrOc1Pwm1 | kCcmrOc2Pwm1;
  t.CCMR2 = kCcmrOc1Pwm1 | kCcmrOc2Pwm1;  // same bit positions for CH3/CH4
  t.CCER = kCcerAllOutputs;
  t.BDTR = kBdtrMoe;
  t.EGR = kEgrUg;
  t.CR1 = kCr1Arpe | kCr1Cen;
  return cfg;
}

void pwmSet(int wheel, const drivers::HBridgeOutput& out) {
  tim8().CCR[wheel & 3] = out.compare;
  pinWrite(kDir[wheel & 3], out.reverse);
}

}  // namespace stm32
}  // namespace omni_fw
