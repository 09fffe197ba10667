#include "board_hal.hpp"

#include "followers_exti.hpp"
#include "gpio.hpp"
#include "iwdg.hpp"
#include "omni_protocol/faults.hpp"
#include "pins.hpp"
#include "regs.hpp"
#include "systick.hpp"
#include "timers.hpp"
#include "usart1.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

BoardHal::BoardHal(const Clocks& clocks) : clocks_(clocks), imu_(spi_, kImuRateHz) {}

void BoardHal::init() {
  gpioEnableClocks();
  pinOutput(kLed, false);
  pwm_ = pwmInit(clocks_);  // outputs at 0 before anything else can move a wheel
  encodersInit();
  followersExtiInit();
  tim3_ext_ = drivers::CounterExtender16(static_cast<std::uint16_t>(motorTimerCount(1)));
  tim4_ext_ = drivers::CounterExtender16(static_cast<std::uint16_t>(motorTimerCount(2)));
  spi_.init();
  if (imu_.init() != drivers::ImuStatus::kOk && imu_.fault()) raiseFault(kFaultImu);
  spi_.setFast(true);
  // The IWDG cannot be stopped once started: only on silicon (QEMU ignores it anyway).
  if (!clocks_.emulator) {
    iwdgStart();
    watchdog_running_ = true;
  }
}

std::uint32_t BoardHal::microseconds() {
  // Milliseconds from the SysTick interrupt count, microseconds from the
  // down-counter; re-read if a tick interrupt came in between.
  const std::uint32_t load = systick().LOAD + 1u;
  std::uint32_t ms, val;
  do {
    ms = systickMillis();
    val = systick().VAL;
  } while (ms != systickMillis());
  // (load - 1 - val) * 1000 < 2^32 for any 24-bit reload at a 1 kHz tick: a 32-bit divide.
  return ms * 1000u + ((load - 1u - val) * 1000u) / load;
}

std::uint32_t BoardHal::motorCounter(int wheel) {
  const std::uint32_t raw = motorTimerCount(wheel);
  if (clocks_.emulator) return 0;
  switch (wheel) {
    case 1:
      return tim3_ext_.update(static_cast<std::uint16_t>(raw));
    case 2:
      return tim4_ext_.update(static_cast<std::uint16_t>(raw));
    default:
      return raw;  // TIM2, TIM5: 32-bit
  }
}

std::uint32_t BoardHal::followerCounter(int follower) {
  // Follower 1 on TIM1 (encoder mode); followers 2 and 3 decoded from EXTI edges.
  const std::uint16_t raw = follower == 0 ? follower1TimerCount() : followerExtiCount(follower - 1);
  return clocks_.emulator ? 0u : raw;
}

ImuStatus BoardHal::readImu(ImuRaw& out) {
  if (imu_.fault()) return ImuStatus::kFault;
  drivers::ImuRaw r;
  r.mag = out.mag;  // the driver leaves mag alone when the AK8963 had nothing new
  if (!imu_.poll(microseconds(), r)) {
    if (imu_.fault()) {
      raiseFault(kFaultImu);
      return ImuStatus::kFault;
    }
    return ImuStatus::kNoNewSample;
  }
  out.accel = r.accel;
  out.gyro = r.gyro;
  out.mag = r.mag;
  return ImuStatus::kNewSample;
}

void BoardHal::setMotor(int wheel, const MotorCommand& command) {
  const float signed_duty = command.reverse ? -command.duty : command.duty;
  pwmSet(wheel, drivers::mapDuty(signed_duty, pwm_));
}

std::size_t BoardHal::uartRead(std::uint8_t* out, std::size_t capacity) {
  return usart1Read(out, capacity);
}

std::size_t BoardHal::uartWrite(const std::uint8_t* data, std::size_t size) {
  return usart1Write(data, size);
}

void BoardHal::kickWatchdog() {
  if (watchdog_running_) iwdgKick();
}

void BoardHal::setStatusLed(bool on) { pinWrite(kLed, on); }

// The protocol's fault word carries the board's bits where they are
// (omni_protocol/faults.hpp): keep the two tables in step.
constexpr bool sameBit(std::uint32_t board, std::uint32_t protocol) { return board == protocol; }
static_assert(sameBit(kFaultHseTimeout, omni::protocol::kFaultHseTimeout) &&
                  sameBit(kFaultPllTimeout, omni::protocol::kFaultPllTimeout) &&
                  sameBit(kFaultLsiTimeout, omni::protocol::kFaultLsiTimeout) &&
                  sameBit(kFaultIwdgTimeout, omni::protocol::kFaultIwdgSetup) &&
                  sameBit(kFaultUsartTxTimeout, omni::protocol::kFaultUsartTimeout) &&
                  sameBit(kFaultSpiTimeout, omni::protocol::kFaultSpiTimeout) &&
                  sameBit(kFaultImu, omni::protocol::kFaultImuMissing) &&
                  sameBit(kFaultIwdgReset, omni::protocol::kFaultIwdgReset) &&
                  sameBit(kFaultTickOverrun, omni::protocol::kFaultTickOverrun) &&
                  sameBit(kFaultRngTimeout, omni::protocol::kFaultRngTimeout),
              "BoardFault bits must match omni_protocol/faults.hpp");

std::uint32_t BoardHal::boardFaults() { return g_board_faults; }

}  // namespace stm32
}  // namespace omni_fw
