#!/usr/bin/env bash
# Writes the firmware image to a board (`make flash`, docs/firmware.md
# "Flashing"). The settings come from the environment, never from a command
# line a shell would parse again:
#   OMNI_FLASH_TOOL   st-flash (default: an ST-LINK on SWD), openocd (the same
#                     through OpenOCD), stm32flash (the STM32's built-in serial
#                     bootloader, AN2606/AN3155, on USART1: BOOT0 high, reset)
#   OMNI_FLASH_PORT   stm32flash only: the serial device, e.g. /dev/ttyUSB0
#                     (an absolute path to a character device, else refused)
#   OMNI_FLASH_BAUD   stm32flash only: baud rate, default 115200 (the
#                     bootloader measures it from the first byte)
#   OMNI_FW_BUILD     the firmware build directory (omni_firmware.elf, .bin)
# Untested on hardware here (no board on this machine).
set -euo pipefail
tool="${OMNI_FLASH_TOOL:-st-flash}"
build="${OMNI_FW_BUILD:-firmware/build}"
elf="$build/omni_firmware.elf"
bin="$build/omni_firmware.bin"

need() {
  command -v "$1" >/dev/null || {
    echo "flash: '$1' not found (apt-get install $2)" >&2
    exit 2
  }
}

case "$tool" in
  st-flash)
    need st-flash stlink-tools
    exec st-flash --reset write "$bin" 0x08000000
    ;;
  openocd)
    need openocd openocd
    exec openocd -f interface/stlink.cfg -f target/stm32f4x.cfg \
      -c "program $elf verify reset exit"
    ;;
  stm32flash)
    need stm32flash stm32flash
    port="${OMNI_FLASH_PORT:-}"
    baud="${OMNI_FLASH_BAUD:-115200}"
    if [[ -z "$port" ]]; then
      echo "flash: FLASH_TOOL=stm32flash needs PORT=/dev/ttyUSB0 (the USB-serial adapter on the board's USART1)" >&2
      exit 2
    fi
    # A path, not an option or a word list: absolute, and a character device.
    if [[ "$port" != /* || ! -c "$port" ]]; then
      printf 'flash: PORT=%q is not a character device (expected a serial port such as /dev/ttyUSB0)\n' "$port" >&2
      exit 2
    fi
    if [[ ! "$baud" =~ ^[0-9]{3,7}$ ]]; then
      printf 'flash: FLASH_BAUD=%q is not a baud rate (digits, e.g. 115200)\n' "$baud" >&2
      exit 2
    fi
    # -w write, -v verify, -g 0x0 start the new image (BOOT0 is still high:
    # the next reset enters the bootloader again until BOOT0 goes low).
    exec stm32flash -b "$baud" -w "$bin" -v -g 0x0 "$port"
    ;;
  *)
    printf 'flash: FLASH_TOOL=%q is not one of st-flash, openocd, stm32flash\n' "$tool" >&2
    exit 2
    ;;
esac
