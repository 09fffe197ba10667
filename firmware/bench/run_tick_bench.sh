#!/usr/bin/env bash
# Instruction count of the firmware core's 1 kHz tick, float and double
# builds side by side: builds bench/tick_bench.cpp for each scalar, boots it
# in QEMU's netduinoplus2 with -icount shift=0 (TIM2 then counts one per
# guest instruction) and prints its report.
#   firmware/bench/run_tick_bench.sh            (from the repository root or anywhere)
# Builds in firmware/build (float) and firmware/build-double (double).
set -euo pipefail
fw="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for scalar in float double; do
  dir="$fw/build"
  [[ "$scalar" == double ]] && dir="$fw/build-double"
  cmake -S "$fw" -B "$dir" -DCMAKE_TOOLCHAIN_FILE="$fw/cmake/arm-none-eabi.cmake" -DCMAKE_BUILD_TYPE=Release \
    -DOMNI_FW_SCALAR=$scalar >/dev/null
  cmake --build "$dir" -j2 --target omni_tick_bench omni_firmware -- --no-print-directory >/dev/null
  echo "== $scalar: $(arm-none-eabi-size -B "$dir/omni_firmware.elf" | tail -n 1 | awk '{print "release image text " $1 " data " $2 " bss " $3}')"
  # The report ends with "done": QEMU is stopped then (or after 120 s).
  out="$(mktemp)"
  qemu-system-arm -M netduinoplus2 -display none -monitor none -serial "file:$out" \
    -icount shift=0 -kernel "$dir/omni_tick_bench.elf" </dev/null 2>/dev/null &
  qemu_pid=$!
  for _ in $(seq 1200); do
    grep -q '^done' "$out" 2>/dev/null && break
    sleep 0.1
  done
  kill "$qemu_pid" 2>/dev/null || true
  wait "$qemu_pid" 2>/dev/null || true
  tr -d '\r' <"$out" | sed -n '/^tick_bench/,/^done/p'
  rm -f "$out"
done
