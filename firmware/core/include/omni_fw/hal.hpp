/// @file hal.hpp
/// @brief The hardware layer of the master microcontroller's firmware: every
///        access of the portable core (omni_fw::Firmware) to the hardware goes
///        through this interface. Two implementations: the STM32F405 board
///        (firmware/stm32/) and the simulated board over the Bullet plant
///        (firmware/sim/), so the simulator and the emulator run the very
///        code the robot runs.
///
/// Rules for an implementation (they keep the core portable and its 1 kHz
/// tick bounded):
/// - Every function returns at once: no waiting on a hardware flag (a
///   peripheral that does not answer is reported, e.g. ImuStatus::kFault).
/// - No heap, no exceptions. Calls come from one context: Firmware::tick()
///   (the 1 kHz timer interrupt or the main loop, as the board decides) and
///   Firmware::poll() (the main loop); an implementation whose UART is
///   interrupt-driven must make uartRead/uartWrite safe against its ISR.
/// - Units: counters are raw hardware counts; IMU values are in the
///   protocol's LSBs (docs/serial_protocol.md), which are the MPU-9250's own
///   register units at the scales listed there.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace omni_fw {

inline constexpr int kNumMotors = 4;     ///< driven omni wheels, paper order 1 FR, 2 RR, 3 RL, 4 FL
inline constexpr int kNumFollowers = 3;  ///< follower (dead-wheel) encoders

/// Output of one H-bridge channel (PWM + direction pin).
struct MotorCommand {
  float duty = 0.f;      ///< PWM duty in [0, 1]: the fraction of the supply voltage applied
  bool reverse = false;  ///< false: drive the wheel in its positive (rolling) direction
};

/// One IMU reading in body axes (REP-103), register units: accel LSB
/// 9.80665/8192 m/s^2 (AFS_SEL 1, +-4 g), gyro LSB 1/131 deg/s (FS_SEL 0,
/// +-250 deg/s), mag LSB 0.15 uT (AK8963 16-bit).
struct ImuRaw {
  std::array<std::int16_t, 3> accel{};
  std::array<std::int16_t, 3> gyro{};
  std::array<std::int16_t, 3> mag{};
};

/// Result of Hal::readImu.
enum class ImuStatus : std::uint8_t {
  kNoNewSample,  ///< no reading since the last call; `out` untouched
  kNewSample,    ///< `out` holds a reading taken since the last call
  kFault,        ///< the sensor does not answer (or failed its identity check); `out` untouched
};

class Hal {
 public:
  // --- time ------------------------------------------------------------------
  /// Free-running microsecond clock, wrapping at 2^32. The core stamps its
  /// messages with its own tick count (tick-exact); it uses this clock only
  /// to measure how long a tick takes (Firmware::stats()).
  virtual std::uint32_t microseconds() = 0;

  // --- sensors ---------------------------------------------------------------
  /// Raw quadrature count of a motor encoder (`wheel` 0..3, paper order),
  /// positive in the wheel's rolling direction. The core uses the low
  /// Config::motor_counter_bits bits (a 16-bit timer extended in software to
  /// 32 bits reports 32).
  virtual std::uint32_t motorCounter(int wheel) = 0;
  /// Raw count of a follower encoder (`follower` 0..2); the core uses the low
  /// Config::follower_counter_bits (<= 16) bits.
  virtual std::uint32_t followerCounter(int follower) = 0;
  /// Latest IMU reading, if one was taken since the last call.
  virtual ImuStatus readImu(ImuRaw& out) = 0;

  // --- actuators -------------------------------------------------------------
  /// Drives one motor. The core calls it for every wheel on every tick.
  virtual void setMotor(int wheel, const MotorCommand& command) = 0;

  // --- host link (USART1, 115200 8N1 on the board) ----------------------------
  /// Received bytes, at most `capacity`; returns how many (0 = none). Never blocks.
  virtual std::size_t uartRead(std::uint8_t* out, std::size_t capacity) = 0;
  /// Offers bytes to the transmitter; returns how many it took (possibly 0
  /// when busy). Never blocks: the core keeps the rest and offers it again.
  virtual std::size_t uartWrite(const std::uint8_t* data, std::size_t size) = 0;

  // --- health ----------------------------------------------------------------
  /// Feeds the hardware watchdog (IWDG on the board). The core calls it once
  /// per tick, so a hung tick resets the MCU.
  virtual void kickWatchdog() = 0;
  /// Status LED (the core blinks it: 1 Hz in a session, 4 Hz without, solid on a fault).
  virtual void setStatusLed(bool on) = 0;
  /// The board's latched fault bits since boot (omni_protocol/faults.hpp
  /// bits 0..9, the STM32 board's `BoardFault`: crystal, PLL, watchdog set-up
  /// and reset, UART/SPI time-outs, ...; 0 on the simulated board unless a
  /// test injects some). The core reports them in FAULTS.
  virtual std::uint32_t boardFaults() = 0;

 protected:
  // Not virtual: the core never deletes a Hal (no heap on the target, and a
  // virtual destructor would pull operator delete into the firmware image).
  ~Hal() = default;
};

}  // namespace omni_fw
