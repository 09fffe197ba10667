#include "clock.hpp"

#include "regs.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

volatile std::uint32_t g_board_faults = 0;

namespace {
// HSE start-up is specified at 2 ms max (STM32F405 datasheet, HSE oscillator
// characteristics); 200,000 polls at 16 MHz are >= 12 ms.
constexpr std::uint32_t kOscPolls = 200000;
constexpr std::uint32_t kQemuSysclkHz = 168000000;  // netduinoplus2's SYSCLK_FRQ

// PLL for an 8 MHz crystal: VCO = 8 MHz / M * N = 336 MHz; SYSCLK = VCO / P =
// 168 MHz; USB/SDIO = VCO / Q = 48 MHz (RM0090 section 7.3.2).
constexpr std::uint32_t kPllM = 8, kPllN = 336, kPllP = 2, kPllQ = 7;
}  // namespace

Clocks startClocks() {
  using namespace rcc_bits;
  Clocks c;
  RccRegs& r = rcc();
  if (r.CR == 0 && r.CFGR == 0) {
    // QEMU's netduinoplus2 models no RCC: its clock is 168 MHz from reset and
    // no crystal will ever report ready. Starting one would only latch a
    // crystal fault that no board has (and make every probe of the image
    // unhealthy); a real F405 reads HSION | HSIRDY here.
    c.emulator = true;
    c.sysclk_hz = c.pclk1_hz = c.pclk2_hz = kQemuSysclkHz;
    return c;
  }

  r.CR = r.CR | kCrHseOn;
  if (!waitFor([&] { return (r.CR & kCrHseRdy) != 0; }, kOscPolls, kFaultHseTimeout)) {
    r.CR = r.CR & ~kCrHseOn;
    return c;  // carry on on the HSI (16 MHz, everything at reset prescalers)
  }
  r.PLLCFGR = kPllM | (kPllN << 6) | (((kPllP / 2) - 1) << 16) | kPllCfgrSrcHse | (kPllQ << 24);
  r.CR = r.CR | kCrPllOn;
  if (!waitFor([&] { return (r.CR & kCrPllRdy) != 0; }, kOscPolls, kFaultPllTimeout)) return c;

  // Flash wait states first (RM0090 section 3.5.1: raise latency before the clock).
  flash().ACR = flash_bits::kAcrLatency5 | flash_bits::kAcrPrften | flash_bits::kAcrIcen |
                flash_bits::kAcrDcen;
  r.CFGR = (r.CFGR & ~kCfgrSwMask) | kCfgrPpre1Div4 | kCfgrPpre2Div2 | kCfgrSwPll;
  if (!waitFor([&] { return (r.CFGR & kCfgrSwsMask) == kCfgrSwsPll; }, kOscPolls,
               kFaultPllTimeout)) {
    r.CFGR = r.CFGR & ~(kCfgrSwMask | (7u << 10) | (7u << 13));  // back to HSI, no prescalers
    return c;
  }
  c.on_pll = true;
  c.sysclk_hz = 168000000;
  c.pclk1_hz = 42000000;
  c.pclk2_hz = 84000000;
  return c;
}

}  // namespace stm32
}  // namespace omni_fw
