// Cost of the firmware core's 1 kHz tick in guest instructions, measured in
// QEMU with -icount shift=0, where TIM2 counts exactly one per instruction
// (firmware/bench/run_tick_bench.sh runs it; docs/firmware.md has the figures).
//
// The tick runs on the real board HAL (register reads of the encoder timers,
// TIM8 compare writes, USART1) through a thin wrapper that gives the loops
// something to do: a session (HELLO), a SET_SPEEDS every 100 ticks (the
// watchdog never trips), encoder counts that advance like wheels at ~5 rad/s,
// and a new IMU sample every 10 ticks, as the MPU-9250 at 100 Hz would.
// What it leaves out: the SPI transfer of the IMU sample itself (QEMU's SPI
// has no device; 22 bytes at 10.5 MHz are ~17 us of polling every 10th tick
// on the board).
//
// Output (USART1): one line per tick class (and the poll() after it, where
// the frames are encoded), then "done".
#include <cstdint>

#include "board_hal.hpp"
#include "clock.hpp"
#include "omni_fw/config.hpp"
#include "omni_fw/firmware.hpp"
#include "omni_protocol/protocol.hpp"
#include "regs.hpp"
#include "systick.hpp"
#include "usart1.hpp"

namespace {

using namespace omni_fw;
namespace proto = omni::protocol;

class BenchHal final : public Hal {
 public:
  explicit BenchHal(stm32::BoardHal& board) : board_(board) {}

  void queue(const proto::WireFrame& w) {
    for (std::size_t i = 0; i < w.size && rx_size_ < sizeof rx_; ++i) rx_[rx_size_++] = w.bytes[i];
  }
  void advance() { ++ticks_; }

  std::uint32_t microseconds() override { return board_.microseconds(); }
  std::uint32_t motorCounter(int wheel) override {
    // The real register read, plus a synthetic wheel (~5 rad/s at 38,400 counts/rev = 31
    // counts/ms).
    return board_.motorCounter(wheel) + ticks_ * (30u + static_cast<std::uint32_t>(wheel));
  }
  std::uint32_t followerCounter(int follower) override {
    return board_.followerCounter(follower) + ticks_;
  }
  ImuStatus readImu(ImuRaw& out) override {
    if (ticks_ % 10u != 0) return ImuStatus::kNoNewSample;
    out.accel = {12, -40, 8192};
    out.gyro = {3, -2, 131};
    out.mag = {200, 125, -300};
    return ImuStatus::kNewSample;
  }
  void setMotor(int wheel, const MotorCommand& command) override {
    board_.setMotor(wheel, command);
  }
  std::size_t uartRead(std::uint8_t* out, std::size_t capacity) override {
    std::size_t n = 0;
    while (rx_pos_ < rx_size_ && n < capacity) out[n++] = rx_[rx_pos_++];
    if (rx_pos_ == rx_size_) rx_pos_ = rx_size_ = 0;
    return n;
  }
  std::size_t uartWrite(const std::uint8_t* data, std::size_t size) override {
    return board_.uartWrite(data, size);
  }
  void kickWatchdog() override { board_.kickWatchdog(); }
  void setStatusLed(bool on) override { board_.setStatusLed(on); }
  std::uint32_t boardFaults() override { return board_.boardFaults(); }

 private:
  stm32::BoardHal& board_;
  std::uint32_t ticks_ = 0;
  std::uint8_t rx_[128]{};
  std::size_t rx_size_ = 0, rx_pos_ = 0;
};

struct Stats {
  std::uint32_t n = 0, min = 0xFFFFFFFFu, max = 0;
  std::uint64_t sum = 0;
  void add(std::uint32_t v) {
    ++n;
    sum += v;
    min = v < min ? v : min;
    max = v > max ? v : max;
  }
};

void writeUint(std::uint32_t v) {
  char s[11];
  int i = 10;
  s[i] = '\0';
  do {
    s[--i] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0 && i > 0);
  stm32::usart1WriteBlocking(s + i);
}

void report(const char* name, const Stats& s) {
  stm32::usart1WriteBlocking(name);
  stm32::usart1WriteBlocking(" n ");
  writeUint(s.n);
  stm32::usart1WriteBlocking(" min ");
  writeUint(s.min);
  stm32::usart1WriteBlocking(" mean ");
  writeUint(s.n ? static_cast<std::uint32_t>(s.sum / s.n) : 0u);
  stm32::usart1WriteBlocking(" max ");
  writeUint(s.max);
  stm32::usart1WriteBlocking("\r\n");
}

/// TIM2 as a free-running 32-bit counter at the timer clock (under
/// -icount shift=0: one count per guest instruction).
inline std::uint32_t counter() { return stm32::tim2().CNT; }

}  // namespace

int main() {
  using namespace omni_fw::stm32;
  const Clocks clocks = startClocks();
  usart1Init(clocks.pclk2_hz, 115200);
  systickStart(clocks.sysclk_hz, 1000);
  static BoardHal board(clocks);
  board.init();
  TimRegs& t2 = tim2();
  t2.CR1 = 0;
  t2.SMCR = 0;
  t2.PSC = 0;
  t2.ARR = 0xFFFFFFFFu;
  t2.EGR = tim_bits::kEgrUg;
  t2.CR1 = tim_bits::kCr1Cen;
  systick().CTRL = 0;  // no interrupt inside a measured tick

  static BenchHal hal(board);
  Config config;
  config.boot_id = 1;
  static Firmware fw(hal, config);

  proto::WireFrame w;
  proto::HelloMsg hello;
  hello.host_nonce = 42;
  proto::encodeMessage(hello, 0, w);
  hal.queue(w);
  fw.poll();

  // The measurement's own cost: two back-to-back counter reads.
  Stats overhead;
  for (int i = 0; i < 100; ++i) {
    const std::uint32_t a = counter();
    const std::uint32_t b = counter();
    overhead.add(b - a);
  }
  // As firmware/stm32/main.cpp runs them: tick(), then poll() (which sends
  // the frames the tick marked due, then reads the UART). Both are measured.
  Stats plain, with_telemetry, with_status;
  Stats poll_plain, poll_telemetry, poll_status;
  std::uint16_t seq = 1;
  for (std::uint32_t tick = 1; tick <= 5000; ++tick) {
    if (tick % 100 == 1) {
      proto::SetSpeedsMsg sp;
      sp.speed_raw = {2500, -2500, 2500, -2500};  // 5 rad/s
      proto::encodeMessage(sp, seq++, w);
      hal.queue(w);
      fw.poll();
    }
    hal.advance();
    __asm volatile("cpsid i" ::: "memory");
    const std::uint32_t a = counter();
    fw.tick();
    const std::uint32_t b = counter();
    fw.poll();
    const std::uint32_t c = counter();
    __asm volatile("cpsie i" ::: "memory");
    const std::uint32_t cost = b - a - overhead.min;
    const std::uint32_t poll_cost = c - b - overhead.min;
    if (fw.ticks() % config.status_period_ticks == 0) {
      with_status.add(cost);
      poll_status.add(poll_cost);
    } else if (fw.ticks() % config.telemetry_period_ticks == 0) {
      with_telemetry.add(cost);
      poll_telemetry.add(poll_cost);
    } else {
      plain.add(cost);
      poll_plain.add(poll_cost);
    }
    usart1PollTx();
  }
  // Pieces of the telemetry tick: the CRC of a TELEMETRY body (61 bytes) and
  // the whole frame encoding (pack + CRC + COBS).
  Stats crc, encode;
  for (int i = 0; i < 20; ++i) {
    std::uint8_t body[61] = {};
    body[0] = static_cast<std::uint8_t>(i);
    const std::uint32_t a = counter();
    const std::uint16_t c = proto::crc16Ccitt(body, sizeof body);
    const std::uint32_t b = counter();
    crc.add(b - a - overhead.min);
    static_cast<void>(c);
    const std::uint32_t e0 = counter();
    proto::encodeMessage(fw.lastTelemetry(), static_cast<std::uint16_t>(i), w);
    const std::uint32_t e1 = counter();
    encode.add(e1 - e0 - overhead.min);
  }
  usart1WriteBlocking("\r\ntick_bench scalar ");
  usart1WriteBlocking(sizeof(Real) == 4 ? "float" : "double");
  usart1WriteBlocking(clocks.emulator
                          ? " (emulator: TIM2 counts instructions under -icount shift=0)"
                          : " (board: TIM2 counts timer clocks)");
  usart1WriteBlocking("\r\n");
  report("tick_plain", plain);
  report("tick_telemetry", with_telemetry);
  report("tick_telemetry_status", with_status);
  report("poll_after_tick_plain", poll_plain);
  report("poll_after_tick_telemetry", poll_telemetry);
  report("poll_after_tick_telemetry_status", poll_status);
  report("crc16_telemetry_body", crc);
  report("encode_telemetry_frame", encode);
  report("counter_overhead", overhead);
  usart1WriteBlocking(fw.flags() & omni::protocol::kFlagWatchdogStop ? "watchdog_stop 1\r\n"
                                                                     : "watchdog_stop 0\r\n");
  // Nothing drops ticks here (they run back to back, SysTick off): the
  // readout of the counter firmware/stm32/main.cpp feeds (noteMissedTicks).
  usart1WriteBlocking("tick_overruns ");
  writeUint(fw.counters().tick_overruns);
  usart1WriteBlocking("\r\n");
  usart1WriteBlocking("done\r\n");
  for (;;) __asm volatile("wfi");
}
