#!/usr/bin/env bash
# Size of the product code (not test/, bench/, fuzz/, tools): lines per room,
# files over 500 lines, functions over 80 lines (Universal Ctags, Debian's
# universal-ctags), and how many C++ files call tcsetattr. The targets the
# team keeps: no file over 500 lines, no function over 80.
#   scripts/code_metrics.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.c' |
  grep -vE '^(test|bench|fuzz)/|/(test|bench|tools)/')
echo "lines per room (product C/C++):"
for f in "${files[@]}"; do
  room=${f%%/*}
  [[ $room == firmware ]] && room=firmware/$(cut -d/ -f2 <<<"$f")
  printf '%s %s\n' "$room" "$(wc -l <"$f")"
done | awk '{n[$1]+=$2; t+=$2} END {for (r in n) printf "  %-22s %6d\n", r, n[r]; printf "  %-22s %6d\n", "total", t}' | sort
echo "files over 500 lines:"
wc -l "${files[@]}" | awk '$2 != "total" && $1 > 500 {printf "  %s (%d)\n", $2, $1; c++} END {if (!c) print "  none"}'
echo "functions over 80 lines:"
if command -v ctags >/dev/null; then
  ctags --kinds-C++=f --kinds-C=f --fields=+ne -f - "${files[@]}" 2>/dev/null | awk -F'\t' '
    {l = ""; e = ""; for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) l = substr($i, 6); if ($i ~ /^end:/) e = substr($i, 5) }
     if (l != "" && e != "" && e - l + 1 > 80) { printf "  %s:%s %s (%d lines)\n", $2, l, $1, e - l + 1; c++ } }
    END {if (!c) print "  none"}'
else
  echo "  (ctags not installed: apt-get install universal-ctags)"
fi
echo "C++ files calling tcsetattr: $(grep -l 'tcsetattr' "${files[@]}" | tr '\n' ' ')"
