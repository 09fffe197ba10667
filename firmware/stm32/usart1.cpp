#include "usart1.hpp"

#include "regs.hpp"
#include "usart_ring.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
// Power-of-two rings: the RX ring is the shared one (usart_ring.hpp); the TX
// ring is the main loop's only.
constexpr std::uint32_t kRxSize = 256;  // 22 ms of line at 115200: > 2 ticks of margin
constexpr std::uint32_t kTxSize = 512;  // 8 telemetry frames
static_assert((kRxSize & (kRxSize - 1)) == 0 && (kTxSize & (kTxSize - 1)) == 0,
              "rings are powers of two");

UsartRxRing<kRxSize> g_rx;
volatile UsartRxCounters g_rx_counters{};
std::uint8_t g_tx[kTxSize];
std::uint32_t g_tx_head = 0, g_tx_tail = 0;  // main loop only
volatile UsartCounters g_counters{};

constexpr std::uint32_t kTxePolls =
    20000;  // one byte at 9600 baud is 1 ms: >= 16,000 polls at 168 MHz
}  // namespace

void usart1Init(std::uint32_t pclk2_hz, std::uint32_t baud) {
  using namespace rcc_bits;
  rcc().AHB1ENR = rcc().AHB1ENR | kAhb1GpioA;
  rcc().APB2ENR = rcc().APB2ENR | kApb2Usart1;
  GpioRegs& a = gpio('A');
  // PA9, PA10: alternate function 7 (USART1), RM0090 section 8.3.2 / datasheet Table 9.
  a.MODER = (a.MODER & ~((3u << 18) | (3u << 20))) | (2u << 18) | (2u << 20);
  a.AFR[1] = (a.AFR[1] & ~((0xFu << 4) | (0xFu << 8))) | (7u << 4) | (7u << 8);
  a.PUPDR = (a.PUPDR & ~(3u << 20)) | (1u << 20);  // pull-up on RX: an open line reads idle

  UsartRegs& u = usart1();
  u.CR1 = 0;
  // Oversampling by 16: BRR = f_pclk / baud, rounded (RM0090 section 30.3.4).
  u.BRR = (pclk2_hz + baud / 2) / baud;
  u.CR2 = 0;  // 1 stop bit
  u.CR3 = 0;  // no flow control, no DMA
  u.CR1 = usart_bits::kCr1Ue | usart_bits::kCr1Te | usart_bits::kCr1Re | usart_bits::kCr1Rxneie;
  nvicEnable(kIrqUsart1, 1);
}

std::size_t usart1Read(std::uint8_t* out, std::size_t capacity) {
  return g_rx.read(out, capacity);
}

std::size_t usart1Write(const std::uint8_t* data, std::size_t size) {
  const std::size_t room = kTxSize - (g_tx_head - g_tx_tail);
  const std::size_t n = size < room ? size : room;
  if (n < size) g_counters.tx_ring_full = g_counters.tx_ring_full + 1;
  for (std::size_t i = 0; i < n; ++i) g_tx[g_tx_head++ & (kTxSize - 1)] = data[i];
  usart1PollTx();
  return n;
}

bool usart1PollTx() {
  UsartRegs& u = usart1();
  while (g_tx_tail != g_tx_head && (u.SR & usart_bits::kSrTxe) != 0) {
    u.DR = g_tx[g_tx_tail++ & (kTxSize - 1)];
  }
  return g_tx_tail != g_tx_head;
}

void usart1WriteBlocking(const char* text) {
  UsartRegs& u = usart1();
  for (; *text != '\0'; ++text) {
    if (!waitFor([&] { return (u.SR & usart_bits::kSrTxe) != 0; }, kTxePolls, kFaultUsartTxTimeout))
      return;
    u.DR = static_cast<std::uint8_t>(*text);
  }
}

UsartCounters usart1Counters() {
  UsartCounters c;
  c.rx_overruns = g_rx_counters.overruns;
  c.rx_noise_framing = g_rx_counters.noise_framing;
  c.rx_ring_full = g_rx_counters.ring_full;
  c.tx_ring_full = g_counters.tx_ring_full;
  return c;
}

}  // namespace stm32
}  // namespace omni_fw

extern "C" void USART1_IRQHandler() {
  using namespace omni_fw::stm32;
  g_rx.onInterrupt(usart1(), g_rx_counters);
}
