#include "spi1.hpp"

#include "gpio.hpp"
#include "regs.hpp"
#include "systick.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
constexpr std::uint32_t kFlagPolls = 5000;  // one byte at 656 kHz is 12 us: ~100 polls at 168 MHz
constexpr std::uint8_t kReadBit = 0x80;
}  // namespace

void Spi1Bus::init() {
  rcc().APB2ENR = rcc().APB2ENR | rcc_bits::kApb2Spi1;
  pinOutput(kImuCs, true);  // deselected
  pinAlternate(kSpiSck);
  pinAlternate(kSpiMiso);
  pinAlternate(kSpiMosi);
  using namespace spi_bits;
  SpiRegs& s = spi1();
  s.CR1 = 0;
  s.CR2 = 0;
  s.CR1 = kCr1Cpha | kCr1Cpol | kCr1Mstr | kCr1BrDiv128 | kCr1Ssm | kCr1Ssi | kCr1Spe;
}

void Spi1Bus::setFast(bool fast) {
  using namespace spi_bits;
  SpiRegs& s = spi1();
  s.CR1 = (s.CR1 & ~kCr1BrMask) | (fast ? kCr1BrDiv8 : kCr1BrDiv128);
}

bool Spi1Bus::transfer(std::uint8_t out, std::uint8_t& in) {
  SpiRegs& s = spi1();
  if (!waitFor([&] { return (s.SR & spi_bits::kSrTxe) != 0; }, kFlagPolls, kFaultSpiTimeout))
    return false;
  s.DR = out;
  if (!waitFor([&] { return (s.SR & spi_bits::kSrRxne) != 0; }, kFlagPolls, kFaultSpiTimeout))
    return false;
  in = static_cast<std::uint8_t>(s.DR);
  return true;
}

bool Spi1Bus::writeRegister(std::uint8_t reg, std::uint8_t value) {
  std::uint8_t ignored = 0;
  pinWrite(kImuCs, false);
  const bool ok =
      transfer(static_cast<std::uint8_t>(reg & ~kReadBit), ignored) && transfer(value, ignored);
  pinWrite(kImuCs, true);
  return ok;
}

bool Spi1Bus::readRegisters(std::uint8_t first_reg, std::uint8_t* out, std::size_t count) {
  std::uint8_t ignored = 0;
  pinWrite(kImuCs, false);
  bool ok = transfer(static_cast<std::uint8_t>(first_reg | kReadBit), ignored);
  for (std::size_t i = 0; ok && i < count; ++i) ok = transfer(0x00, out[i]);
  pinWrite(kImuCs, true);
  return ok;
}

void Spi1Bus::delayMs(std::uint32_t ms) { stm32::delayMs(ms); }

}  // namespace stm32
}  // namespace omni_fw
