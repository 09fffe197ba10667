#include "usart2.hpp"

#include "regs.hpp"
#include "usart_ring.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
// 2 KiB: ~100 sensor frames, far more than one tick's worth (one frame per tick).
constexpr std::uint32_t kRxSize = 2048;
constexpr unsigned kIrqUsart2 = 38;              // RM0090 Table 61
constexpr std::uint32_t kApb1Usart2 = 1u << 17;  // RCC_APB1ENR USART2EN
constexpr std::uint32_t kTxePolls = 20000;

inline UsartRegs& usart2() { return at<UsartRegs>(0x40004400); }

UsartRxRing<kRxSize> g_rx;
volatile UsartRxCounters g_rx_counters{};
}  // namespace

void usart2Init(std::uint32_t pclk1_hz, std::uint32_t baud) {
  rcc().AHB1ENR = rcc().AHB1ENR | rcc_bits::kAhb1GpioA;
  rcc().APB1ENR = rcc().APB1ENR | kApb1Usart2;
  GpioRegs& a = gpio('A');
  // PA2, PA3: alternate function 7 (USART2), datasheet Table 9.
  a.MODER = (a.MODER & ~((3u << 4) | (3u << 6))) | (2u << 4) | (2u << 6);
  a.AFR[0] = (a.AFR[0] & ~((0xFu << 8) | (0xFu << 12))) | (7u << 8) | (7u << 12);
  a.PUPDR = (a.PUPDR & ~(3u << 6)) | (1u << 6);  // pull-up on RX
  UsartRegs& u = usart2();
  u.CR1 = 0;
  u.BRR = (pclk1_hz + baud / 2) / baud;  // oversampling by 16 (RM0090 section 30.3.4)
  u.CR2 = 0;
  u.CR3 = 0;
  u.CR1 = usart_bits::kCr1Ue | usart_bits::kCr1Te | usart_bits::kCr1Re | usart_bits::kCr1Rxneie;
  nvicEnable(kIrqUsart2, 1);
}

std::size_t usart2Read(std::uint8_t* out, std::size_t capacity) { return g_rx.read(out, capacity); }

std::size_t usart2Write(const std::uint8_t* data, std::size_t size) {
  UsartRegs& u = usart2();
  for (std::size_t i = 0; i < size; ++i) {
    if (!waitFor([&] { return (u.SR & usart_bits::kSrTxe) != 0; }, kTxePolls, kFaultUsartTxTimeout))
      return i;
    u.DR = data[i];
  }
  return size;
}

std::uint32_t usart2RxLost() { return g_rx_counters.overruns + g_rx_counters.ring_full; }

}  // namespace stm32
}  // namespace omni_fw

extern "C" void USART2_IRQHandler() {
  using namespace omni_fw::stm32;
  g_rx.onInterrupt(usart2(), g_rx_counters);
}
