#!/usr/bin/env bash
# `make flash`'s settings are checked, and never run as code: every bad
# FLASH_TOOL / PORT / FLASH_BAUD is refused with a message naming it (exit 2),
# and a value holding make or shell syntax runs nothing (the marker file
# stays absent). `-o firmware -o deps`: the image is not rebuilt, except in
# the last case, where the firmware build's sub-make must not see PORT either
# (an up-to-date image: `make test` builds it first).
#   test/firmware/flash_settings.sh REPO_DIR
set -uo pipefail
repo="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
skip=(-o firmware -o deps)

expect_refused() {  # WHAT-THE-MESSAGE-SAYS make-arguments...
  local says="$1"
  shift
  local out rc
  out="$(make -s -C "$repo" "${skip[@]}" flash "$@" 2>&1)"
  rc=$?
  if ((rc == 0)) || ! grep -q -- "$says" <<<"$out"; then
    echo "FAIL: make flash $* exited $rc without '$says':"
    echo "$out"
    fails=$((fails + 1))
  fi
  if [[ -e "$tmp/ran" ]]; then
    echo "FAIL: make flash $* ran the text it was given"
    fails=$((fails + 1))
    rm -f "$tmp/ran"
  fi
}

expect_refused "needs PORT=" FLASH_TOOL=stm32flash
expect_refused "is not a character device" FLASH_TOOL=stm32flash PORT=/etc/hostname
expect_refused "is not a character device" FLASH_TOOL=stm32flash PORT=dev/null
expect_refused "is not a character device" FLASH_TOOL=stm32flash "PORT=-b9600"
expect_refused "is not a character device" FLASH_TOOL=stm32flash "PORT=\$(shell touch $tmp/ran)"
expect_refused "is not a character device" FLASH_TOOL=stm32flash "PORT=/dev/null\"; touch $tmp/ran; \""
expect_refused "is not a character device" FLASH_TOOL=stm32flash "PORT=/dev/null \$\$(touch $tmp/ran)"
expect_refused "is not a baud rate" FLASH_TOOL=stm32flash PORT=/dev/null "FLASH_BAUD=\$(shell touch $tmp/ran)"
expect_refused "is not a baud rate" FLASH_TOOL=stm32flash PORT=/dev/null "FLASH_BAUD=115200 -u"
expect_refused "is not one of st-flash, openocd, stm32flash" "FLASH_TOOL=\$(shell touch $tmp/ran)"
expect_refused "is not one of st-flash, openocd, stm32flash" "FLASH_TOOL=st-flash; touch $tmp/ran"
skip=(-o deps)
expect_refused "is not a character device" FLASH_TOOL=stm32flash "PORT=\$(shell touch $tmp/ran)"
((fails == 0)) && echo "flash settings: all refused, nothing run"
exit $((fails > 0))
