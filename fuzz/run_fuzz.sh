#!/usr/bin/env bash
# Builds every libFuzzer target of fuzz/CMakeLists.txt (clang,
# -fsanitize=fuzzer,address,undefined, every report fatal; the project's own
# CMake build in BUILD_DIR) and runs each for SECONDS (default 60), starting from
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
touch "$out/COLCON_IGNORE"  # not a package for colcon's crawl of the tree
# The project's own CMake build (fuzz/CMakeLists.txt lists the targets and the
# libraries that hold their parsers), every file instrumented for coverage.
san="-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all"
PATH=/usr/bin:$PATH cmake -S "$src" -B "$out" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS=-O1 -g $san" "-DCMAKE_EXE_LINKER_FLAGS=$san" "-DCMAKE_SHARED_LINKER_FLAGS=$san" \
  -DOMNI_BUILD_FUZZ=ON -DOMNI_BUILD_OMNI_ROS=OFF -DCATKIN_ENABLE_TESTING=OFF \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 >"$out/configure.log" 2>&1 || { tail -n 40 "$out/configure.log"; exit 1; }
declare -A binary=()
targets=()
while read -r name path; do
  targets+=("$name")
  binary[$name]=$path
done <"$out/fuzz_targets.txt"
cmake --build "$out" --target "${targets[@]}" -- -j"$(nproc)" >"$out/build.log" 2>&1 || { tail -n 60 "$out/build.log"; exit 1; }

printf '\n%-20s %10s %8s %8s %8s  %s\n' target executions exec/s cov ft findings
status=0
for t in "${targets[@]}"; do
  work=$out/$t.corpus
  mkdir -p "$work" "$out/$t.findings"
  cp -n "$here/corpus/$t"/* "$work"/ 2>/dev/null || true
  rc=0
  (cd "$out/$t.findings" && "${binary[$t]}" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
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
