/// @file spi1.hpp
/// @brief SPI1 master (mode 3, 8-bit, software chip select) as the
///        drivers' RegisterBus, for the MPU-9250. Every flag wait is bounded
///        (a missing sensor or, under QEMU, an SPI without devices makes the
///        transfers complete with 0x00 or time out: never a hang).
#pragma once

#include <cstddef>
#include <cstdint>

#include "omni_fw/drivers/register_bus.hpp"

namespace omni_fw {
namespace stm32 {

class Spi1Bus final : public drivers::RegisterBus {
 public:
  /// Configures SPI1 at 656 kHz (the MPU-9250's configuration registers allow <= 1 MHz).
  void init();
  /// 10.5 MHz for the sensor data registers (<= 20 MHz), after configuration.
  void setFast(bool fast);
  bool writeRegister(std::uint8_t reg, std::uint8_t value) override;
  bool readRegisters(std::uint8_t first_reg, std::uint8_t* out, std::size_t count) override;
  void delayMs(std::uint32_t ms) override;

 private:
  bool transfer(std::uint8_t out, std::uint8_t& in);
};

}  // namespace stm32
}  // namespace omni_fw
