/* Linker script for the STM32F405RG/VG (RM0090 Rev 19, section 2.3 "Memory
 * map", section 3.3 "Embedded Flash memory"): 1 MiB flash at 0x08000000,
 * 128 KiB contiguous SRAM (SRAM1 112 KiB + SRAM2 16 KiB) at 0x20000000.
 * The 64 KiB CCM RAM at 0x10000000 is deliberately unused: QEMU's
 * netduinoplus2 has none, and the firmware fits in SRAM1 anyway.
 * No heap: there is no .heap section and _sbrk is not provided, so any
 * malloc/new in the image fails at link time. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K - 16
  /* The last 16 bytes: the boot entropy word run_qemu.sh writes under QEMU
   * (stm32/boot_id.hpp, kBootEntropyAddress); never touched by start-up. */
  ENTROPY (rw) : ORIGIN = 0x2001FFF0, LENGTH = 16
}

/* Main stack (MSP) size; the only stack (no RTOS). */
_stack_size = 4K;

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  _sidata = LOADADDR(.data);
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /* Not zeroed at start-up: survives a reset without power loss. */
  .noinit (NOLOAD) : ALIGN(4)
  {
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  /* The stack is a section of its own so that arm-none-eabi-size counts it
   * in RAM use (the 16 KiB RAM budget includes the stack). */
  .stack (NOLOAD) : ALIGN(8)
  {
    _sstack = .;
    . = . + _stack_size;
    . = ALIGN(8);
    _estack = .;
  } > RAM

  /DISCARD/ : { *(.note.*) *(.comment) }
}
