#!/usr/bin/env bash
# `make test-sanitize`: the whole suite (rostests included) built with
# AddressSanitizer + UndefinedBehaviorSanitizer + float-cast-overflow (which
# GCC's -fsanitize=undefined does not include), every report fatal
# (-fno-sanitize-recover=all). Its own build, install and log spaces
# (build-sanitize/, install-sanitize/, log-sanitize/), so it never disturbs
# `make build`. Ends with the same summary line as `make test`.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
here="$PWD"
spaces=(--build-base build-sanitize --install-base install-sanitize)
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# -jN without the -l load limit colcon adds: on a shared, loaded machine -l2
# serialises the build to one job.
export MAKEFLAGS=${MAKEFLAGS:--j$(nproc)}
start=$(date +%s)
colcon --log-base log-sanitize build "${spaces[@]}" --base-paths . --event-handlers console_direct- \
  --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=$flags" "-DCMAKE_SHARED_LINKER_FLAGS=$flags" \
  || { tail -n 80 log-sanitize/latest_build/omni_robot/stdout_stderr.log; exit 1; }
built=$(date +%s)
echo "test-sanitize: build took $((built - start)) s"

# halt_on_error/abort: a report fails the test that caused it. Leak checking
# stays on for our code; scripts/lsan.supp lists the leaks of ROS's and other
# system libraries (each with its reason).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$here/scripts/lsan.supp:print_suppressions=0"
rm -rf build-sanitize/omni_robot/test_results build-sanitize/omni_robot/Testing
colcon --log-base log-sanitize test "${spaces[@]}" --base-paths . --return-code-on-test-failure \
  --event-handlers console_direct+ --ctest-args --output-on-failure
test_rc=$?
echo
echo "==== sanitized test results (build $((built - start)) s, tests $(($(date +%s) - built)) s) ===="
/usr/bin/python3 scripts/test_summary.py build-sanitize/omni_robot
summary_rc=$?
((test_rc == 0 && summary_rc == 0))
