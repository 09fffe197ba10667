/// @file register_bus.hpp
/// @brief The abstract register interface a sensor driver talks to: SPI1 on
///        the board, a fake register file in the host tests.
#pragma once

#include <cstddef>
#include <cstdint>

namespace omni_fw {
namespace drivers {

class RegisterBus {
 public:
  /// Writes one register. False when the bus transfer did not complete
  /// (a timed-out hardware flag), not when the device ignores it.
  virtual bool writeRegister(std::uint8_t reg, std::uint8_t value) = 0;
  /// Reads `count` consecutive registers from `first_reg` (burst). False on
  /// a bus time-out; `out` is then unspecified.
  virtual bool readRegisters(std::uint8_t first_reg, std::uint8_t* out, std::size_t count) = 0;
  /// Waits `ms` milliseconds (start-up delays of the sensor's datasheet).
  virtual void delayMs(std::uint32_t ms) = 0;

 protected:
  ~RegisterBus() = default;  // never deleted through this interface (no heap)
};

}  // namespace drivers
}  // namespace omni_fw
