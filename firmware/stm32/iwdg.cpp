#include "iwdg.hpp"

#include "regs.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
constexpr std::uint32_t kPolls = 200000;
}

void iwdgStart() {
  RccRegs& r = rcc();
  r.CSR = r.CSR | rcc_bits::kCsrLsiOn;
  waitFor([&] { return (r.CSR & rcc_bits::kCsrLsiRdy) != 0; }, kPolls, kFaultLsiTimeout);
  IwdgRegs& w = iwdg();
  w.KR = 0xCCCC;  // start (also starts the LSI if it is not running)
  w.KR = 0x5555;  // unlock PR and RLR
  w.PR = 0;       // /4
  w.RLR = 400;
  waitFor([&] { return (w.SR & 3u) == 0; }, kPolls, kFaultIwdgTimeout);
  w.KR = 0xAAAA;
}

bool lastResetWasWatchdog() {
  RccRegs& r = rcc();
  const bool wd = (r.CSR & rcc_bits::kCsrIwdgRstf) != 0;
  r.CSR = r.CSR | rcc_bits::kCsrRmvf;
  return wd;
}

}  // namespace stm32
}  // namespace omni_fw
