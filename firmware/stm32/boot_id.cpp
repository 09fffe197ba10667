#include "boot_id.hpp"

#include "regs.hpp"
#include "wait.hpp"

namespace omni_fw {
namespace stm32 {

namespace {
// Survives a reset without power loss (not zeroed by the start-up code).
__attribute__((section(".noinit"))) std::uint32_t g_reset_counter;

std::uint32_t mix(std::uint32_t x) {  // a 32-bit finaliser (murmur3 fmix32)
  x ^= x >> 16;
  x *= 0x85EBCA6Bu;
  x ^= x >> 13;
  x *= 0xC2B2AE35u;
  x ^= x >> 16;
  return x;
}

std::uint32_t hardwareRandom() {
  rcc().AHB2ENR = rcc().AHB2ENR | rng_bits::kAhb2RngEn;
  RngRegs& r = rng();
  r.CR = rng_bits::kCrRngen;
  std::uint32_t value = 0;
  // A number takes 40 periods of the 48 MHz clock (RM0090 section 24.3.1); the
  // bound covers a PLL48 that never started (then DRDY never comes).
  if (waitFor([&] { return (r.SR & rng_bits::kSrDrdy) != 0 && (r.SR & rng_bits::kSrErrors) == 0; },
              10000, kFaultRngTimeout)) {
    value = r.DR;
  }
  r.CR = 0;
  return value;
}
}  // namespace

std::uint32_t makeBootId(bool emulator) {
  g_reset_counter = g_reset_counter + 1;
  const std::uint32_t entropy =
      emulator ? *reinterpret_cast<volatile std::uint32_t*>(kBootEntropyAddress) : hardwareRandom();
  const std::uint32_t id = mix(entropy ^ mix(g_reset_counter));
  return id != 0 ? id : 1u;
}

}  // namespace stm32
}  // namespace omni_fw
