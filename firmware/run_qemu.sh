#!/usr/bin/env bash
# Boots a firmware image in QEMU's netduinoplus2 (an STM32F405) with USART1 on
# a pseudo-terminal, and prints the pty path as the FIRST line on stdout (like
# `omni mcu-emulator`), so that `omni probe --port PTY`, `omni run --backend
# serial --port PTY` or the ROS driver can be pointed at it.
#   firmware/run_qemu.sh [ELF] [extra qemu args...]
# Default ELF: firmware/build/omni_firmware.elf. QEMU's own messages go to
# stderr. Runs until killed (SIGINT/SIGTERM stop QEMU too).
#
# -icount shift=0: the guest's virtual clock advances 1 ns per instruction
# while it runs and follows real time while it sleeps in WFI, so SysTick (and
# hence mcu_time_us) does not lose ticks when the host is busy, and TIM2
# counts guest instructions exactly (the tick cost measurement uses that).
# OMNI_QEMU_ICOUNT=0 runs QEMU's default (real-time) clock instead.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
elf="${1:-$here/build/omni_firmware.elf}"
(($# > 0)) && shift
if [[ ! -f "$elf" ]]; then
  echo "run_qemu.sh: no firmware image '$elf' (run 'make firmware' first)" >&2
  exit 2
fi
if ! command -v qemu-system-arm >/dev/null; then
  echo "run_qemu.sh: qemu-system-arm not found (apt-get install qemu-system-arm)" >&2
  exit 2
fi
# boot_id: the netduinoplus2 has no RNG; put a random word where the firmware
# looks for one (stm32/boot_id.hpp, kBootEntropyAddress = 0x2001FFF0).
entropy=$(od -An -N4 -tu4 /dev/urandom | tr -d ' ')
icount=(-icount shift=0)
[[ "${OMNI_QEMU_ICOUNT:-1}" == 0 ]] && icount=()

# QEMU announces "char device redirected to /dev/pts/N (label serial0)" on
# its stdout; read it from a pipe, print the path, then pass the rest to stderr.
exec 3< <(exec qemu-system-arm -M netduinoplus2 -nographic -monitor none \
  -serial pty "${icount[@]}" -kernel "$elf" \
  -device "loader,addr=0x2001FFF0,data=$entropy,data-len=4" "$@" 2>&1)
qemu_pid=$!
trap 'kill "$qemu_pid" 2>/dev/null || true' EXIT INT TERM
pty=""
while IFS= read -r -t 30 line <&3; do
  if [[ "$line" =~ redirected\ to\ (/dev/pts/[0-9]+) ]]; then
    pty="${BASH_REMATCH[1]}"
    break
  fi
  echo "$line" >&2
done
if [[ -z "$pty" ]]; then
  echo "run_qemu.sh: QEMU did not report a pty (see the messages above)" >&2
  exit 1
fi
echo "$pty"
cat <&3 >&2 &
wait "$qemu_pid"
