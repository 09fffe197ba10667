#!/usr/bin/env bash
# `make lint`: clang-tidy 14 with the repository's .clang-tidy over every C++
# source file of the build (compile_commands.json of `make build`, which sets
# CMAKE_EXPORT_COMPILE_COMMANDS). Passes only with zero warnings.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
db=build/omni_robot
[[ -f $db/compile_commands.json ]] || { echo "lint: no $db/compile_commands.json (run make build)" >&2; exit 1; }
tidy=$(command -v clang-tidy-14 || command -v clang-tidy)
# Our sources only: not files generated into build/ (messages, catkin's stubs).
mapfile -t files < <(/usr/bin/python3 - "$db/compile_commands.json" "$root" <<'PY'
import json, os, sys
root = sys.argv[2]
seen = set()
for e in json.load(open(sys.argv[1])):
    f = os.path.normpath(os.path.join(e["directory"], e["file"]))
    if f.startswith(root + "/") and not f.startswith(root + "/build") and f not in seen:
        seen.add(f)
        print(f)
PY
)
log=$(mktemp)
start=$(date +%s)
# -extra-arg: GCC's -Wpedantic flags and clang agree; silence clang-only notes about GCC options.
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 4 "$tidy" -p "$db" --quiet \
  --extra-arg=-Wno-unknown-warning-option --extra-arg=-Wno-ignored-optimization-argument >"$log" 2>/dev/null
warnings=$(grep -cE '^/.*: (warning|error): ' "$log" || true)
grep -E '^/.*: (warning|error): ' "$log" | sort -u | sed "s|$root/||" | head -200
echo "lint: ${#files[@]} files, $warnings warning(s), $(($(date +%s) - start)) s (clang-tidy $("$tidy" --version | sed -n 's/.*version \([0-9.]*\).*/\1/p'))"
rm -f "$log"
((warnings == 0))
