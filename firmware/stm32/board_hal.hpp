/// @file board_hal.hpp
/// @brief omni_fw::Hal on the STM32F405 board: the encoder timers (16-bit
///        ones extended to 32 bits), TIM8 PWM + direction pins, the
///        MPU-9250 on SPI1, USART1, the IWDG and the status LED.
///
/// Under an emulator (Clocks::emulator: QEMU's netduinoplus2) the timers
/// exist but have no encoder mode and count their clock instead, so the
/// motor and follower counters read as "no motion" there (the registers are
/// still read, so the tick costs what it costs on the board).
#pragma once

#include <cstddef>
#include <cstdint>

#include "clock.hpp"
#include "omni_fw/drivers/counter_extender.hpp"
#include "omni_fw/drivers/hbridge.hpp"
#include "omni_fw/drivers/mpu9250.hpp"
#include "omni_fw/hal.hpp"
#include "spi1.hpp"

namespace omni_fw {
namespace stm32 {

/// The MPU-9250's output rate (the TELEMETRY default is 100 Hz: one new
/// IMU reading per sample).
constexpr std::uint16_t kImuRateHz = 100;

class BoardHal final : public Hal {
 public:
  explicit BoardHal(const Clocks& clocks);
  /// Sets up the peripherals (USART1 and SysTick are up already) and the IMU
  /// (~150 ms). Never hangs: faults in g_board_faults and imuStatus().
  void init();

  std::uint32_t microseconds() override;
  std::uint32_t motorCounter(int wheel) override;
  std::uint32_t followerCounter(int follower) override;
  ImuStatus readImu(ImuRaw& out) override;
  void setMotor(int wheel, const MotorCommand& command) override;
  std::size_t uartRead(std::uint8_t* out, std::size_t capacity) override;
  std::size_t uartWrite(const std::uint8_t* data, std::size_t size) override;
  void kickWatchdog() override;
  void setStatusLed(bool on) override;
  std::uint32_t boardFaults() override;

  drivers::ImuStatus imuStatus() const { return imu_.status(); }
  bool emulator() const { return clocks_.emulator; }

 private:
  Clocks clocks_;
  drivers::HBridgeConfig pwm_{};
  drivers::CounterExtender16 tim3_ext_, tim4_ext_;
  Spi1Bus spi_;
  drivers::Mpu9250 imu_;
  bool watchdog_running_ = false;
};

}  // namespace stm32
}  // namespace omni_fw
