#include "usart2.hpp"

#include "regs.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
// 2 KiB: ~40 sensor frames, far more than one tick's worth (one frame per tick).
constexpr std::uint32_t kRxSize = 2048;
static_assert((kRxSize & (kRxSize - 1)) == 0, "the ring is a power of two");
constexpr unsigned kIrqUsart2 = 38;        // RM0090 Table 61
constexpr std::uint32_t kApb1Usart2 = 1u << 17;  // RCC_APB1ENR USART2EN
constexpr std::uint32_t kTxePolls = 20000;

inline UsartRegs& usart2() { return at<UsartRegs>(0x40004400); }

std::uint8_t g_rx[kRxSize];
volatile std::uint32_t g_rx_head = 0;  // written by the ISR
volatile std::uint32_t g_rx_tail = 0;  // written by the main loop
volatile std::uint32_t g_rx_lost = 0;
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

std::size_t usart2Read(std::uint8_t* out, std::size_t capacity) {
  const std::uint32_t head = g_rx_head;
  std::size_t n = 0;
  std::uint32_t tail = g_rx_tail;
  while (tail != head && n < capacity) out[n++] = g_rx[tail++ & (kRxSize - 1)];
  g_rx_tail = tail;
  return n;
}

std::size_t usart2Write(const std::uint8_t* data, std::size_t size) {
  UsartRegs& u = usart2();
  for (std::size_t i = 0; i < size; ++i) {
    if (!waitFor([&] { return (u.SR & usart_bits::kSrTxe) != 0; }, kTxePolls, kFaultUsartTxTimeout))
      return i;
    u.DR = data[i];
  }
  return size;
}

std::uint32_t usart2RxLost() { return g_rx_lost; }

}  // namespace stm32
}  // namespace omni_fw

extern "C" void USART2_IRQHandler() {
  using namespace omni_fw::stm32;
  UsartRegs& u = usart2();
  const std::uint32_t sr = u.SR;  // SR then DR clears RXNE and the error flags
  if ((sr & (usart_bits::kSrRxne | usart_bits::kSrOre)) == 0) return;
  const auto byte = static_cast<std::uint8_t>(u.DR);
  if ((sr & usart_bits::kSrOre) != 0) g_rx_lost = g_rx_lost + 1;
  if ((sr & usart_bits::kSrRxne) == 0) return;
  const std::uint32_t head = g_rx_head;
  if (head - g_rx_tail >= kRxSize) {
    g_rx_lost = g_rx_lost + 1;
    return;
  }
  g_rx[head & (kRxSize - 1)] = byte;
  g_rx_head = head + 1;
}
