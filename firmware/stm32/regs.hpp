/// @file regs.hpp
/// @brief The STM32F405 registers this firmware uses, and nothing else
///        (Debian ships no CMSIS device header or libopencm3).
///
/// Sections are those of ST's RM0090 Rev 19 ("STM32F405/415, STM32F407/417,
/// STM32F427/437 and STM32F429/439 reference manual"), and of ST's PM0214
/// Rev 10 (the Cortex-M4 programming manual) for the core peripherals. Each
/// block lists only the registers and bits the firmware touches; offsets are
/// from the peripheral's base address (RM0090 section 2.3, Table 1, memory map).
#pragma once

#include <cstdint>

namespace omni_fw {
namespace stm32 {

using reg32 = volatile std::uint32_t;

template <class Block>
inline Block& at(std::uintptr_t base) {
  return *reinterpret_cast<Block*>(base);
}

// ---------------------------------------------------------------------------
// RCC, reset and clock control: RM0090 section 7.3 (STM32F405xx/07xx).
// ---------------------------------------------------------------------------
struct RccRegs {
  reg32 CR;        // 0x00, 7.3.1
  reg32 PLLCFGR;   // 0x04, 7.3.2
  reg32 CFGR;      // 0x08, 7.3.3
  reg32 CIR;       // 0x0C
  reg32 AHB1RSTR;  // 0x10
  reg32 AHB2RSTR;  // 0x14
  reg32 AHB3RSTR;  // 0x18
  reg32 reserved0;
  reg32 APB1RSTR;  // 0x20
  reg32 APB2RSTR;  // 0x24
  reg32 reserved1[2];
  reg32 AHB1ENR;  // 0x30, 7.3.10
  reg32 AHB2ENR;  // 0x34
  reg32 AHB3ENR;  // 0x38
  reg32 reserved2;
  reg32 APB1ENR;  // 0x40, 7.3.13
  reg32 APB2ENR;  // 0x44, 7.3.14
  reg32 reserved3[11];
  reg32 CSR;  // 0x74, 7.3.21
};
static_assert(sizeof(RccRegs) == 0x78, "RCC layout");
inline RccRegs& rcc() { return at<RccRegs>(0x40023800); }
namespace rcc_bits {
constexpr std::uint32_t kCrHsiOn = 1u << 0, kCrHsiRdy = 1u << 1;
constexpr std::uint32_t kCrHseOn = 1u << 16, kCrHseRdy = 1u << 17;
constexpr std::uint32_t kCrPllOn = 1u << 24, kCrPllRdy = 1u << 25;
constexpr std::uint32_t kPllCfgrSrcHse = 1u << 22;
constexpr std::uint32_t kCfgrSwMask = 3u << 0, kCfgrSwPll = 2u << 0;
constexpr std::uint32_t kCfgrSwsMask = 3u << 2, kCfgrSwsPll = 2u << 2;
constexpr std::uint32_t kCfgrPpre1Div4 = 5u << 10, kCfgrPpre2Div2 = 4u << 13;
constexpr std::uint32_t kAhb1GpioA = 1u << 0, kAhb1GpioB = 1u << 1, kAhb1GpioC = 1u << 2,
                        kAhb1GpioD = 1u << 3;
constexpr std::uint32_t kApb1Tim2 = 1u << 0, kApb1Tim3 = 1u << 1, kApb1Tim4 = 1u << 2,
                        kApb1Tim5 = 1u << 3;
constexpr std::uint32_t kApb2Tim1 = 1u << 0, kApb2Tim8 = 1u << 1, kApb2Usart1 = 1u << 4,
                        kApb2Spi1 = 1u << 12;
constexpr std::uint32_t kCsrLsiOn = 1u << 0, kCsrLsiRdy = 1u << 1;
constexpr std::uint32_t kCsrRmvf = 1u << 24;      // clears the reset flags
constexpr std::uint32_t kCsrIwdgRstf = 1u << 29;  // last reset by the IWDG
}  // namespace rcc_bits

// ---------------------------------------------------------------------------
// Flash interface: RM0090 section 3.9.1 (FLASH_ACR): 5 wait states at 168 MHz
// and 2.7-3.6 V (Table 10).
// ---------------------------------------------------------------------------
struct FlashRegs {
  reg32 ACR;  // 0x00
};
inline FlashRegs& flash() { return at<FlashRegs>(0x40023C00); }
namespace flash_bits {
constexpr std::uint32_t kAcrLatency5 = 5u, kAcrPrften = 1u << 8, kAcrIcen = 1u << 9,
                        kAcrDcen = 1u << 10;
}

// ---------------------------------------------------------------------------
// GPIO: RM0090 section 8.4 (ports A..E at 0x40020000 + 0x400 * n).
// ---------------------------------------------------------------------------
struct GpioRegs {
  reg32 MODER;    // 0x00, 8.4.1: 00 input, 01 output, 10 alternate function
  reg32 OTYPER;   // 0x04
  reg32 OSPEEDR;  // 0x08
  reg32 PUPDR;    // 0x0C
  reg32 IDR;      // 0x10
  reg32 ODR;      // 0x14
  reg32 BSRR;     // 0x18, 8.4.7: set in bits 0..15, reset in 16..31
  reg32 LCKR;     // 0x1C
  reg32 AFR[2];   // 0x20 AFRL, 0x24 AFRH, 8.4.9-10
};
static_assert(sizeof(GpioRegs) == 0x28, "GPIO layout");
inline GpioRegs& gpio(char port) {
  return at<GpioRegs>(0x40020000u + 0x400u * static_cast<unsigned>(port - 'A'));
}

// ---------------------------------------------------------------------------
// USART1: RM0090 section 30.6 (on APB2, base 0x40011000).
// ---------------------------------------------------------------------------
struct UsartRegs {
  reg32 SR;   // 0x00, 30.6.1
  reg32 DR;   // 0x04
  reg32 BRR;  // 0x08, 30.6.3: USARTDIV = f_pclk / (16 * baud), 12.4 fixed point
  reg32 CR1;  // 0x0C
  reg32 CR2;  // 0x10 (stop bits: 00 = 1)
  reg32 CR3;  // 0x14
};
inline UsartRegs& usart1() { return at<UsartRegs>(0x40011000); }
namespace usart_bits {
constexpr std::uint32_t kSrPe = 1u << 0, kSrFe = 1u << 1, kSrNf = 1u << 2, kSrOre = 1u << 3;
constexpr std::uint32_t kSrRxne = 1u << 5, kSrTc = 1u << 6, kSrTxe = 1u << 7;
constexpr std::uint32_t kCr1Re = 1u << 2, kCr1Te = 1u << 3, kCr1Rxneie = 1u << 5, kCr1Ue = 1u << 13;
}  // namespace usart_bits

// ---------------------------------------------------------------------------
// Timers. TIM1/TIM8 (advanced control): RM0090 section 17.4; TIM2..TIM5
// (general purpose; TIM2 and TIM5 are 32-bit, TIM3 and TIM4 16-bit):
// section 18.4. The common register layout is the same up to CCR4.
// ---------------------------------------------------------------------------
struct TimRegs {
  reg32 CR1;     // 0x00: CEN bit 0, ARPE bit 7
  reg32 CR2;     // 0x04
  reg32 SMCR;    // 0x08, 18.4.3: SMS = 011 encoder mode 3 (count on both TI1 and TI2 edges)
  reg32 DIER;    // 0x0C
  reg32 SR;      // 0x10
  reg32 EGR;     // 0x14: UG bit 0 loads PSC/ARR
  reg32 CCMR1;   // 0x18, 18.4.7: CC1S/CC2S = 01 input on TI1/TI2; OC1M = 110 PWM mode 1
  reg32 CCMR2;   // 0x1C
  reg32 CCER;    // 0x20, 18.4.9: CCxE output enable
  reg32 CNT;     // 0x24
  reg32 PSC;     // 0x28
  reg32 ARR;     // 0x2C
  reg32 RCR;     // 0x30 (TIM1/8 only)
  reg32 CCR[4];  // 0x34..0x40
  reg32 BDTR;    // 0x44 (TIM1/8 only), 17.4.18: MOE bit 15 enables the outputs
};
static_assert(sizeof(TimRegs) == 0x48, "TIM layout");
inline TimRegs& tim1() { return at<TimRegs>(0x40010000); }
inline TimRegs& tim8() { return at<TimRegs>(0x40010400); }
inline TimRegs& tim2() { return at<TimRegs>(0x40000000); }
inline TimRegs& tim3() { return at<TimRegs>(0x40000400); }
inline TimRegs& tim4() { return at<TimRegs>(0x40000800); }
inline TimRegs& tim5() { return at<TimRegs>(0x40000C00); }
namespace tim_bits {
constexpr std::uint32_t kCr1Cen = 1u << 0, kCr1Arpe = 1u << 7;
constexpr std::uint32_t kSmcrEncoderMode3 = 3u << 0;
constexpr std::uint32_t kCcmr1Ti1Ti2Inputs = (1u << 0) | (1u << 8);  // CC1S = 01, CC2S = 01
constexpr std::uint32_t kCcmrOc1Pwm1 = (6u << 4) | (1u << 3);        // OC1M = 110, OC1PE
constexpr std::uint32_t kCcmrOc2Pwm1 = (6u << 12) | (1u << 11);      // OC2M = 110, OC2PE
constexpr std::uint32_t kCcerAllOutputs = (1u << 0) | (1u << 4) | (1u << 8) | (1u << 12);
constexpr std::uint32_t kEgrUg = 1u << 0;
constexpr std::uint32_t kBdtrMoe = 1u << 15;
}  // namespace tim_bits

// ---------------------------------------------------------------------------
// SPI1: RM0090 section 28.5 (on APB2, base 0x40013000).
// ---------------------------------------------------------------------------
struct SpiRegs {
  reg32 CR1;  // 0x00, 28.5.1
  reg32 CR2;  // 0x04
  reg32 SR;   // 0x08, 28.5.3
  reg32 DR;   // 0x0C
};
inline SpiRegs& spi1() { return at<SpiRegs>(0x40013000); }
namespace spi_bits {
constexpr std::uint32_t kCr1Cpha = 1u << 0, kCr1Cpol = 1u << 1, kCr1Mstr = 1u << 2;
constexpr std::uint32_t kCr1BrMask = 7u << 3;
constexpr std::uint32_t kCr1BrDiv128 =
    6u << 3;  // 84 MHz / 128 = 656 kHz (MPU-9250 configuration: <= 1 MHz)
constexpr std::uint32_t kCr1BrDiv8 =
    2u << 3;  // 84 MHz / 8 = 10.5 MHz (MPU-9250 sensor registers: <= 20 MHz)
constexpr std::uint32_t kCr1Spe = 1u << 6, kCr1Ssi = 1u << 8, kCr1Ssm = 1u << 9;
constexpr std::uint32_t kSrRxne = 1u << 0, kSrTxe = 1u << 1, kSrBsy = 1u << 7;
}  // namespace spi_bits

// ---------------------------------------------------------------------------
// IWDG, independent watchdog: RM0090 section 21.4 (clocked by the ~32 kHz LSI).
// ---------------------------------------------------------------------------
struct IwdgRegs {
  reg32 KR;   // 0x00: 0x5555 unlock PR/RLR, 0xAAAA reload, 0xCCCC start
  reg32 PR;   // 0x04: prescaler /4 << PR
  reg32 RLR;  // 0x08: 12-bit reload
  reg32 SR;   // 0x0C: PVU bit 0, RVU bit 1 (update in progress)
};
inline IwdgRegs& iwdg() { return at<IwdgRegs>(0x40003000); }

// ---------------------------------------------------------------------------
// SYSCFG (EXTI line to port selection): RM0090 section 9.2 (APB2, base
// 0x40013800; clock RCC_APB2ENR bit 14). EXTI: RM0090 section 12.3 (base
// 0x40013C00).
// ---------------------------------------------------------------------------
struct SyscfgRegs {
  reg32 MEMRMP;     // 0x00
  reg32 PMC;        // 0x04
  reg32 EXTICR[4];  // 0x08..0x14, 9.2.3-9.2.6: 4 bits per line, 0 = port A, 3 = port D
};
inline SyscfgRegs& syscfg() { return at<SyscfgRegs>(0x40013800); }
constexpr std::uint32_t kApb2SyscfgEn = 1u << 14;

struct ExtiRegs {
  reg32 IMR;    // 0x00: interrupt mask (1 = enabled)
  reg32 EMR;    // 0x04
  reg32 RTSR;   // 0x08: rising edge trigger
  reg32 FTSR;   // 0x0C: falling edge trigger
  reg32 SWIER;  // 0x10
  reg32 PR;     // 0x14: pending, cleared by writing 1
};
inline ExtiRegs& exti() { return at<ExtiRegs>(0x40013C00); }

// ---------------------------------------------------------------------------
// RNG, random number generator: RM0090 section 24.4 (AHB2, base 0x50060800;
// clocked by the PLL's 48 MHz output). Seeds boot_id on the real target.
// ---------------------------------------------------------------------------
struct RngRegs {
  reg32 CR;  // 0x00: RNGEN bit 2
  reg32 SR;  // 0x04: DRDY bit 0, CECS bit 1, SECS bit 2
  reg32 DR;  // 0x08
};
inline RngRegs& rng() { return at<RngRegs>(0x50060800); }
namespace rng_bits {
constexpr std::uint32_t kCrRngen = 1u << 2, kSrDrdy = 1u << 0, kSrErrors = (1u << 1) | (1u << 2);
constexpr std::uint32_t kAhb2RngEn = 1u << 6;  // RCC_AHB2ENR, RM0090 section 7.3.11
}  // namespace rng_bits

// ---------------------------------------------------------------------------
// Cortex-M4 core peripherals (PM0214): SysTick section 4.5, NVIC section 4.3,
// SCB section 4.4 (VTOR, AIRCR) and 4.6.1 (CPACR, FPU access), DWT (ARMv7-M
// Architecture Reference Manual, section C1.8; DEMCR.TRCENA enables it).
// ---------------------------------------------------------------------------
struct SysTickRegs {
  reg32 CTRL;  // 0xE000E010: ENABLE bit 0, TICKINT bit 1, CLKSOURCE bit 2 (processor clock)
  reg32 LOAD;  // 24-bit reload
  reg32 VAL;
  reg32 CALIB;
};
inline SysTickRegs& systick() { return at<SysTickRegs>(0xE000E010); }

struct NvicRegs {
  reg32 ISER[8];  // 0xE000E100
};
inline NvicRegs& nvic() { return at<NvicRegs>(0xE000E100); }
/// Interrupt priority registers, one byte per IRQ (PM0214 4.3.7); the
/// STM32F4 implements the upper 4 bits.
inline volatile std::uint8_t* nvicIpr() {
  return reinterpret_cast<volatile std::uint8_t*>(0xE000E400);
}

inline reg32& scbVtor() { return *reinterpret_cast<reg32*>(0xE000ED08); }
inline reg32& scbAircr() { return *reinterpret_cast<reg32*>(0xE000ED0C); }
inline reg32& scbCpacr() { return *reinterpret_cast<reg32*>(0xE000ED88); }
inline reg32& demcr() { return *reinterpret_cast<reg32*>(0xE000EDFC); }
inline reg32& dwtCtrl() { return *reinterpret_cast<reg32*>(0xE0001000); }
inline reg32& dwtCyccnt() { return *reinterpret_cast<reg32*>(0xE0001004); }
/// SysTick exception priority (SHPR3 bits 31:24), PM0214 4.4.8.
inline reg32& scbShpr3() { return *reinterpret_cast<reg32*>(0xE000ED20); }

/// Device IRQ numbers (RM0090 section 12.2, Table 61, vector table).
enum Irq : unsigned { kIrqExti0 = 6, kIrqExti1 = 7, kIrqExti2 = 8, kIrqExti3 = 9, kIrqUsart1 = 37 };

inline void nvicEnable(unsigned irq, std::uint8_t priority) {
  nvicIpr()[irq] = static_cast<std::uint8_t>(priority << 4);
  nvic().ISER[irq / 32] = 1u << (irq % 32);
}

}  // namespace stm32
}  // namespace omni_fw
