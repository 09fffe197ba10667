// Start-up code and vector table of the STM32F405 (RM0090 Rev 19 section
// 12.2, Table 61: 16 Cortex-M4 exceptions + 82 device interrupts).
// Reset_Handler enables the FPU, copies .data, zeroes .bss, runs the static
// constructors and calls main(). No heap, no exceptions: nothing else of the
// C runtime is needed.
#include <cstdint>

#include "regs.hpp"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// ISO C++ forbids calling ::main; reach the application's main() by its symbol.
int application_main() __asm__("main");

void Reset_Handler();
void Default_Handler();
// Handlers main.cpp or the board layer may define; the rest stay on Default_Handler.
void NMI_Handler() __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler() __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler() __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler() __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler() __attribute__((weak, alias("Default_Handler")));
void SVC_Handler() __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler() __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler() __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler() __attribute__((weak, alias("Default_Handler")));
void USART1_IRQHandler() __attribute__((weak, alias("Default_Handler")));
void USART2_IRQHandler() __attribute__((weak, alias("Default_Handler")));  // PIL plant link
void EXTI0_IRQHandler() __attribute__((weak, alias("Default_Handler")));
void EXTI1_IRQHandler() __attribute__((weak, alias("Default_Handler")));
void EXTI2_IRQHandler() __attribute__((weak, alias("Default_Handler")));
void EXTI3_IRQHandler() __attribute__((weak, alias("Default_Handler")));
}

namespace {
constexpr unsigned kDeviceIrqs = 82;
constexpr unsigned kUsart1Irq = omni_fw::stm32::kIrqUsart1;

using Vector = void (*)();
struct VectorTable {
  std::uint32_t* initial_sp;
  Vector core[15];
  Vector irq[kDeviceIrqs];
};

constexpr VectorTable makeTable() {
  VectorTable t{&_estack, {}, {}};
  t.core[0] = Reset_Handler;
  t.core[1] = NMI_Handler;
  t.core[2] = HardFault_Handler;
  t.core[3] = MemManage_Handler;
  t.core[4] = BusFault_Handler;
  t.core[5] = UsageFault_Handler;
  // core[6..9] reserved (0)
  t.core[10] = SVC_Handler;
  t.core[11] = DebugMon_Handler;
  // core[12] reserved
  t.core[13] = PendSV_Handler;
  t.core[14] = SysTick_Handler;
  for (unsigned i = 0; i < kDeviceIrqs; ++i) t.irq[i] = Default_Handler;
  t.irq[kUsart1Irq] = USART1_IRQHandler;
  t.irq[38] = USART2_IRQHandler;  // RM0090 Table 61
  t.irq[omni_fw::stm32::kIrqExti0] = EXTI0_IRQHandler;
  t.irq[omni_fw::stm32::kIrqExti1] = EXTI1_IRQHandler;
  t.irq[omni_fw::stm32::kIrqExti2] = EXTI2_IRQHandler;
  t.irq[omni_fw::stm32::kIrqExti3] = EXTI3_IRQHandler;
  return t;
}
}  // namespace

__attribute__((section(".isr_vector"), used)) const VectorTable g_vector_table = makeTable();

extern "C" void Reset_Handler() {
  // Full access to CP10/CP11 (the FPU) before any floating-point instruction
  // (PM0214 section 4.6.1); the barriers make it take effect at once.
  omni_fw::stm32::scbCpacr() |= (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");

  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  for (void (**ctor)() = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();

  application_main();
  // main() never returns; if it does, stop here (the IWDG resets a real board).
  for (;;) __asm volatile("wfi");
}

extern "C" void Default_Handler() {
  // An unexpected interrupt or a fault: hang so that the IWDG resets the board
  // (on the real target); under QEMU, a debugger finds the core here.
  for (;;) __asm volatile("nop");
}
