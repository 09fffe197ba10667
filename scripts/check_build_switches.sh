#!/usr/bin/env bash
# Proves that every OMNI_BUILD_<ROOM>=OFF configures and builds (the promise
# of the top-level CMakeLists.txt): one build space (build-switches/, -O0;
# the test suites are configured, so a suite that needs a room switched off
# fails here, and built with `tests` in SWITCH_TARGETS), first with every room on, then reconfigured with one room off at a
# time and built again. Reconfiguring in place rebuilds only what the switch
# changes (a room left out, a room compiled without a backend), so the check
# costs one quick build plus the differences (OMNI_ROS, last, the most: the
# message generation it switches off changes every target's include path). Prints one line per switch and
# exits non-zero on the first that fails, with the end of its log.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
out=build-switches
mkdir -p "$out"
touch "$out/COLCON_IGNORE"
read -r -a targets <<<"${SWITCH_TARGETS:-all}"
rooms=(OMNI_SIM OMNI_EMULATOR OMNI_SERIAL OMNI_HOST OMNI_CALIBRATION OMNI_CLI OMNI_ROS)
all_on=()
for room in "${rooms[@]}"; do all_on+=("-DOMNI_BUILD_${room}=ON"); done

build() {  # build LABEL CMAKE_ARGS...
  local label=$1 start log
  shift
  start=$(date +%s)
  log=$out/$label.log
  if cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O0 \
       -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@" >"$log" 2>&1 &&
     cmake --build "$out" --target "${targets[@]}" -- -j"$(nproc)" >>"$log" 2>&1; then
    printf 'build switches: %-32s ok (%d s)\n' "$label" $(($(date +%s) - start))
  else
    printf 'build switches: %-32s FAILED (%s)\n' "$label" "$log"
    tail -n 40 "$log"
    exit 1
  fi
}

build all_on "${all_on[@]}"
for room in "${rooms[@]}"; do
  args=("${all_on[@]/#-DOMNI_BUILD_${room}=ON/-DOMNI_BUILD_${room}=OFF}")
  build "OMNI_BUILD_${room}=OFF" "${args[@]}"
done
