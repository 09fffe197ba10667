#!/usr/bin/env bash
# Fails when the firmware image exceeds its budget (64 KiB of flash,
# 16 KiB of RAM, the stack included). Registered as a ctest entry, so that a
# budget overrun counts as a failed test in `make test`.
#   firmware/check_size.sh ELF [FLASH_MAX_BYTES] [RAM_MAX_BYTES]
set -euo pipefail
elf="${1:?usage: check_size.sh ELF [FLASH_MAX] [RAM_MAX]}"
flash_max="${2:-65536}"
ram_max="${3:-16384}"
if [[ ! -f "$elf" ]]; then
  echo "check_size: no firmware image '$elf' (make firmware builds it)" >&2
  exit 1
fi
# Berkeley format: text (code + rodata + vectors) data bss (stack included).
read -r text data bss _ < <(arm-none-eabi-size -B "$elf" | tail -n 1)
flash=$((text + data))
ram=$((data + bss))
echo "check_size: $(basename "$elf"): flash $flash of $flash_max bytes, RAM $ram of $ram_max bytes (stack included)"
rc=0
if ((flash > flash_max)); then echo "check_size: FLASH over budget by $((flash - flash_max)) bytes" >&2; rc=1; fi
if ((ram > ram_max)); then echo "check_size: RAM over budget by $((ram - ram_max)) bytes" >&2; rc=1; fi
exit $rc
