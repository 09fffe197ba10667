/// @file faults.hpp
/// @brief The microcontroller's fault word (the FAULTS message of protocol
///        v1, docs/serial_protocol.md): every bit, its name and the sentence
///        a person reads, in ONE table. The firmware sets the bits, the host
///        (LinkSession, omni probe, the driver's diagnostics, the refusal to
///        drive) names them from here.
///
/// Bits 0..9 are the STM32 board's latched faults at the same positions as
/// firmware/stm32/wait.hpp `BoardFault` (the board hal returns them as they
/// are; a static_assert there keeps the two in step). The core adds IMU
/// (bit 6) from the IMU's answer, TICK_OVERRUN (bit 8) from its missed-tick
/// count, CONFIG_ERROR and RUNAWAY_WHEEL_1..4.
///
/// No dependencies, no allocation: compiled for the MCU too.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace omni {
namespace protocol {

enum FaultBit : std::uint32_t {
  kFaultHseTimeout = 1u << 0,
  kFaultPllTimeout = 1u << 1,
  kFaultLsiTimeout = 1u << 2,
  kFaultIwdgSetup = 1u << 3,
  kFaultUsartTimeout = 1u << 4,
  kFaultSpiTimeout = 1u << 5,
  kFaultImuMissing = 1u << 6,
  kFaultIwdgReset = 1u << 7,
  kFaultTickOverrun = 1u << 8,
  kFaultRngTimeout = 1u << 9,
  kFaultConfigError = 1u << 10,
  kFaultRunawayWheel1 = 1u << 12,  ///< wheel i (paper order, 1-based) is bit 11 + i
  kFaultRunawayWheel2 = 1u << 13,
  kFaultRunawayWheel3 = 1u << 14,
  kFaultRunawayWheel4 = 1u << 15,
};

/// The bits a board reports (Hal::boardFaults()); the core owns the rest.
inline constexpr std::uint32_t kBoardFaultMask = 0x3FFu;

/// Runaway bit of wheel index i (0..3).
constexpr std::uint32_t runawayFaultBit(int wheel) {
  return static_cast<std::uint32_t>(kFaultRunawayWheel1) << wheel;
}

/// Whether a fault stops the robot from driving (false: a note, e.g. the
/// board runs on its internal oscillator, or reset once by its watchdog).
enum class FaultSeverity : std::uint8_t { kWarning, kBlocking };

struct FaultInfo {
  std::uint32_t bit;
  const char* name;     ///< snake_case, for JSON and diagnostics keys
  const char* message;  ///< one sentence for a person
  FaultSeverity severity;
};

inline constexpr std::array<FaultInfo, 15> kFaultTable{{
    {kFaultHseTimeout, "hse_timeout",
     "the 8 MHz crystal did not start: the microcontroller runs on its 16 MHz internal "
     "oscillator (UART baud and loop timing less accurate)",
     FaultSeverity::kWarning},
    {kFaultPllTimeout, "pll_timeout",
     "the PLL did not lock: the microcontroller runs on its 16 MHz internal oscillator",
     FaultSeverity::kWarning},
    {kFaultLsiTimeout, "lsi_timeout",
     "the hardware watchdog's LSI oscillator did not start: a hung microcontroller is not reset",
     FaultSeverity::kBlocking},
    {kFaultIwdgSetup, "iwdg_setup_timeout",
     "the hardware watchdog (IWDG) could not be configured: a hung microcontroller is not reset",
     FaultSeverity::kBlocking},
    {kFaultUsartTimeout, "usart_timeout",
     "the host UART's transmitter did not become ready: bytes to the host were dropped",
     FaultSeverity::kWarning},
    {kFaultSpiTimeout, "spi_timeout", "an SPI transfer to the IMU timed out (SPI1 did not answer)",
     FaultSeverity::kWarning},
    {kFaultImuMissing, "imu_missing",
     "the microcontroller reports no IMU (MPU-9250 did not answer)", FaultSeverity::kBlocking},
    {kFaultIwdgReset, "iwdg_reset",
     "the microcontroller was reset by its hardware watchdog (a tick hung) since power-up",
     FaultSeverity::kWarning},
    {kFaultTickOverrun, "tick_overrun",
     "the microcontroller missed 1 kHz control ticks (its loop ran late)", FaultSeverity::kWarning},
    {kFaultRngTimeout, "rng_timeout",
     "the random number generator gave no number: boot_id comes from the reset counter only",
     FaultSeverity::kWarning},
    {kFaultConfigError, "config_error",
     "the firmware's configuration is invalid: its motors stay off", FaultSeverity::kBlocking},
    {kFaultRunawayWheel1, "runaway_wheel_1",
     "wheel 1 (front right) ran away from its set point: the microcontroller cut its motor",
     FaultSeverity::kBlocking},
    {kFaultRunawayWheel2, "runaway_wheel_2",
     "wheel 2 (rear right) ran away from its set point: the microcontroller cut its motor",
     FaultSeverity::kBlocking},
    {kFaultRunawayWheel3, "runaway_wheel_3",
     "wheel 3 (rear left) ran away from its set point: the microcontroller cut its motor",
     FaultSeverity::kBlocking},
    {kFaultRunawayWheel4, "runaway_wheel_4",
     "wheel 4 (front left) ran away from its set point: the microcontroller cut its motor",
     FaultSeverity::kBlocking},
}};

/// The table entry of one bit (nullptr for a bit the table does not know:
/// a newer firmware's; the host reports it as "fault_bit_N").
inline const FaultInfo* faultInfo(std::uint32_t bit) {
  for (const FaultInfo& f : kFaultTable) {
    if (f.bit == bit) return &f;
  }
  return nullptr;
}

/// Bits of `faults` that stop the robot from driving (unknown bits count:
/// a fault the host cannot name is not waved through).
inline std::uint32_t blockingFaults(std::uint32_t faults) {
  std::uint32_t out = 0;
  for (int b = 0; b < 32; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((faults & bit) == 0) continue;
    const FaultInfo* f = faultInfo(bit);
    if (f == nullptr || f->severity == FaultSeverity::kBlocking) out |= bit;
  }
  return out;
}

}  // namespace protocol
}  // namespace omni
