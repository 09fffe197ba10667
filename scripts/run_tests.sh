#!/usr/bin/env bash
# Runs the whole suite through colcon and ends with one summary line
# ("tests: N passed, N failed, N skipped"). Exit code non-zero on any failure.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rm -rf build/omni_robot/test_results build/omni_robot/Testing
colcon test --base-paths . --return-code-on-test-failure \
  --event-handlers console_direct+ \
  --ctest-args --output-on-failure
test_rc=$?
echo
echo "==== test results ===="
/usr/bin/python3 scripts/test_summary.py build/omni_robot
summary_rc=$?
((test_rc == 0 && summary_rc == 0))
