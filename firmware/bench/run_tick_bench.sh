#!/usr/bin/env bash
# Instruction count of the firmware core's 1 kHz tick, float and double
# builds side by side: builds bench/tick_bench.cpp for each scalar, boots it
# in QEMU's netduinoplus2 with -icount shift=0 (TIM2 then counts one per
# guest instruction) and prints its report.
#   firmware/bench/run_tick_bench.sh            (from the repository root or anywhere)
# Builds in firmware/build (float) and firmware/build-double (double).
# The budget: the float build (the release image) must take at most
# TICK_BUDGET_INSTRUCTIONS (2,000: ~12 us of the 1 ms tick at 168 MHz, leaving
# the main loop its poll()) in its worst tick of every class, or the script
# exits 1. The double build is the cost comparison only (no budget).
set -euo pipefail
fw="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
budget=2000
status=0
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
  report="$(tr -d '\r' <"$out" | sed -n '/^tick_bench/,/^done/p')"
  rm -f "$out"
  echo "$report"
  [[ "$scalar" == float ]] || continue
  # "tick_<class> n N min A mean B max C": the worst (max) of each class.
  worst() { awk -v k="$1" '$1 == k { print $NF }' <<<"$report"; }
  plain="$(worst tick_plain)" tel="$(worst tick_telemetry)" st="$(worst tick_telemetry_status)"
  if [[ -z "$plain" || -z "$tel" || -z "$st" ]]; then
    echo "run_tick_bench.sh: no report from the float bench (QEMU did not finish?)" >&2
    status=1
    continue
  fi
  echo "worst tick (float, instructions): plain $plain, telemetry due $tel, status due $st (budget $budget)"
  for v in "$plain" "$tel" "$st"; do
    if ((v > budget)); then
      echo "run_tick_bench.sh: a tick took $v instructions, over the budget of $budget" >&2
      status=1
    fi
  done
done
exit "$status"
