/// @file pil_board_hal.hpp
/// @brief omni_fw::Hal of the processor-in-the-loop image
///        (omni_firmware_pil.elf, docs/firmware.md "Processor in the loop"):
///        the host link, clocks, SysTick and LED as on the board, but the
///        sensors and actuators are a plant on USART2. Each tick's encoder,
///        follower and IMU registers arrive in one PLANT_SENSORS frame; the
///        duties the core sets leave in one PLANT_DUTIES frame stamped with
///        the core's tick count. The image runs a tick only when the
///        sensors for it are there (lock-step): the plant, not SysTick,
///        paces the core, so an emulator slower than real time stays exact.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "omni_fw/hal.hpp"
#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"
#include "wait.hpp"

// Not in the release image: the board HAL (board_hal.hpp) reads the real
// timers, SPI IMU and drives TIM8.

namespace omni_fw {
namespace stm32 {

class PilBoardHal final : public Hal {
 public:
  /// Sends PLANT_DUTIES for tick `tick` with the duties in force (0 at boot).
  void sendDuties(std::uint32_t tick);
  /// Takes the plant link's bytes; returns true once the sensors for tick
  /// `tick` have been added to the counters (a frame for another tick is
  /// counted and dropped).
  bool sensorsReadyFor(std::uint32_t tick);
  /// The wheel-loop settings the plant sent at boot (PLANT_CONFIG), if any.
  bool haveConfig() const { return have_config_; }
  const omni::protocol::PlantConfigMsg& plantConfig() const { return config_; }
  /// PLANT_SENSORS frames dropped because they were not for the next tick.
  std::uint32_t outOfStep() const { return out_of_step_; }

  std::uint32_t microseconds() override;
  std::uint32_t motorCounter(int wheel) override { return motor_[static_cast<std::size_t>(wheel)]; }
  std::uint32_t followerCounter(int follower) override {
    return follower_[static_cast<std::size_t>(follower)];
  }
  ImuStatus readImu(ImuRaw& out) override;
  void setMotor(int wheel, const MotorCommand& command) override {
    duty_[static_cast<std::size_t>(wheel)] = command.reverse ? -command.duty : command.duty;
  }
  std::size_t uartRead(std::uint8_t* out, std::size_t capacity) override;
  std::size_t uartWrite(const std::uint8_t* data, std::size_t size) override;
  void kickWatchdog() override {}  // QEMU has no IWDG (and the image runs only there)
  void setStatusLed(bool on) override;
  /// The board's latched faults (stm32/wait.hpp), as the board HAL reports them.
  std::uint32_t boardFaults() override { return g_board_faults; }

 private:
  // The counter registers: 0 at reset, as the board's timers; the plant
  // sends what they gain each tick.
  std::array<std::uint32_t, kNumMotors> motor_{};
  std::array<std::uint32_t, kNumFollowers> follower_{};
  std::uint32_t latched_tick_ = 0;  // the tick whose sensors are in the counters
  ImuRaw imu_{};
  bool imu_new_ = false;
  omni::protocol::PlantConfigMsg config_{};
  bool have_config_ = false;
  std::array<float, kNumMotors> duty_{};
  omni::protocol::FrameParser parser_{};
  std::uint16_t tx_seq_ = 0;
  std::uint32_t out_of_step_ = 0;
};

}  // namespace stm32
}  // namespace omni_fw
