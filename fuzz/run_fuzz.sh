#!/usr/bin/env bash
# Builds every libFuzzer target (clang, -fsanitize=fuzzer,address,undefined,
# every report fatal) and runs each for SECONDS (default 60), starting from
# the seed corpus in fuzz/corpus/<target>/ (copied: new inputs stay in
# BUILD_DIR, the repository's corpus stays small). Prints, per target, the
# executions, the edge coverage libFuzzer measured and the findings.
#   fuzz/run_fuzz.sh [SECONDS] [BUILD_DIR]      (make fuzz FUZZ_SECONDS=N)
# Needs clang and libclang-rt-14-dev (scripts/debian-packages.txt).
set -euo pipefail
seconds=${1:-60}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$here/..
out=${2:-$src/build-fuzz}
cxx=${CXX_FUZZ:-clang++}
mkdir -p "$out"
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all
       -I"$src/omni_core/include" -I"$src/omni_io/include" -I"$src/omni_config/include"
       -I"$src/omni_host/include" -I"$src/omni_sim/include" -I"$src/omni_cli/include" -I/usr/include/eigen3
       -I"$src/firmware/core/include"
       -DOMNI_FUZZ_CONFIG_DIR="\"$src/config\"")
# The protocol code is moving from omni_serial/ to omni_protocol/: use whichever holds it.
proto_inc=$src/omni_serial/include
proto_src=("$src/omni_serial/src/parser.cpp" "$src/omni_serial/src/protocol.cpp")
if [[ -d $src/omni_protocol ]]; then
  proto_inc=$src/omni_protocol/include
  mapfile -t proto_src < <(ls "$src"/omni_protocol/src/*.cpp)
fi
config_src=("$src/omni_config/src/yaml_file.cpp" "$src/omni_config/src/robot_spec.cpp")
declare -A sources=(
  [fuzz_frame_parser]="${proto_src[*]}"
  [fuzz_waypoint_file]="${config_src[*]} $src/omni_cli/src/route.cpp"
  [fuzz_robot_yaml]="${config_src[*]} $src/omni_sim/src/sim_config.cpp $src/omni_host/src/host_config.cpp"
  [fuzz_control_yaml]="${config_src[*]} $src/omni_host/src/host_config.cpp"
  [fuzz_noise_yaml]="${config_src[*]} $src/omni_sim/src/sim_config.cpp"
)
targets=(fuzz_frame_parser fuzz_waypoint_file fuzz_robot_yaml fuzz_control_yaml fuzz_noise_yaml)
for t in "${targets[@]}"; do
  # shellcheck disable=SC2086  # the source lists are split on purpose
  "$cxx" "${flags[@]}" -I"$proto_inc" "$here/$t.cpp" ${sources[$t]} -lyaml-cpp -o "$out/$t"
done

printf '\n%-20s %10s %8s %8s %8s  %s\n' target executions exec/s cov ft findings
status=0
for t in "${targets[@]}"; do
  work=$out/$t.corpus
  mkdir -p "$work" "$out/$t.findings"
  cp -n "$here/corpus/$t"/* "$work"/ 2>/dev/null || true
  rc=0
  (cd "$out/$t.findings" && "$out/$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$work" >"$out/$t.log" 2>&1) || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$out/$t.log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$out/$t.log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$out/$t.log" | tail -1 | cut -d' ' -f2)
  found=$(find "$out/$t.findings" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  ((rc == 0 && found == 0)) || status=1
  printf '%-20s %10s %8s %8s %8s  %s\n' "$t" "${execs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" \
    "$([[ $found == 0 && $rc == 0 ]] && echo none || echo "$found file(s) in $out/$t.findings, log $out/$t.log")"
done
exit $status
