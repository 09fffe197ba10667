/// @file boot_id.hpp
/// @brief A boot_id that differs at every boot or reset (protocol INFO and
///        STATUS): the hardware RNG on the board, mixed with a reset counter
///        kept in uninitialised RAM; under QEMU (no RNG) run_qemu.sh writes a
///        random word to kBootEntropyAddress before the core starts.
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

/// Fixed address of the entropy word (the last 16 bytes of SRAM, outside
/// every section: see stm32f405.ld). run_qemu.sh uses the same number.
constexpr std::uintptr_t kBootEntropyAddress = 0x2001FFF0;

/// Never 0 (the protocol reserves it for "unknown").
std::uint32_t makeBootId(bool emulator);

}  // namespace stm32
}  // namespace omni_fw
