#!/usr/bin/env bash
# `omni calibrate` through the processor-in-the-loop image (docs/firmware.md,
# "Processor in the loop"): boots firmware/build/omni_firmware_pil.elf in QEMU
# under `omni mcu-emulator --firmware`, drives the whole calibration routine
# over the serial backend, and writes OUT_DIR/cal.yaml. Over serial the
# measured offsets come from a person or a file; this script writes a file of
# small made-up offsets (0.5 mm, -0.5 mm, 0.02 deg per leg, as the serial
# test of test/cli/test_calibrate.cpp does): it proves the path end to end,
# not the fit. About 185 s of robot time, ten minutes of wall time at QEMU's
# lock-step pace here, so it is a script, not a test.
#   scripts/pil_calibrate.sh [OUT_DIR]     (default out/pil_calibrate; needs make build firmware)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out="${1:-out/pil_calibrate}"
omni="$PWD/install/omni_robot/lib/omni_robot/omni"
elf="$PWD/firmware/build/omni_firmware_pil.elf"
[[ -x "$omni" ]] || { echo "pil_calibrate: no $omni (run make build)" >&2; exit 2; }
[[ -f "$elf" ]] || { echo "pil_calibrate: no $elf (run make firmware)" >&2; exit 2; }
mkdir -p "$out"

legs=("+x run" "-x run" "+x run" "-x run" "+x run" "-x run"
      "+y run" "-y run" "+y run" "-y run" "+y run" "-y run"
      "spin CCW" "spin CCW" "spin CW" "spin CW" "spin CCW" "spin CW"
      "counter-clockwise square" "clockwise square" "counter-clockwise square" "clockwise square")
{
  echo "points:"
  for leg in "${legs[@]}"; do
    echo "  - {leg: \"$leg\", dx_mm: 0.5, dy_mm: -0.5, dyaw_deg: 0.02}"
  done
} >"$out/measurements.yaml"

coproc emu { exec "$omni" mcu-emulator --firmware "$elf" --start=-0.5,-0.5 --truth-out "$out/truth.txt"; }
# shellcheck disable=SC2154 # emu_PID: set by coproc
trap 'kill "$emu_PID" 2>/dev/null || true' EXIT
pty=""
read -r -t 60 pty <&"${emu[0]}" || true
[[ "$pty" == /dev/pts/* ]] || { echo "pil_calibrate: the emulator gave no pty" >&2; exit 1; }
echo "pil_calibrate: the PIL image's host link is $pty"
start=$(date +%s)
"$omni" calibrate --backend serial --port "$pty" --measurements "$out/measurements.yaml" \
  --out "$out/cal.yaml" --json >"$out/cal.json"
echo "pil_calibrate: $out/cal.yaml written after $(($(date +%s) - start)) s of wall time"
/usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
print("routine %.1f s + validation %.1f s of robot time; converged: %s" %
      (d["routine_s"], d["validation_s"], d["converged"]))' "$out/cal.json"
