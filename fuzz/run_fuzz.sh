#!/bin/sh
# Builds the frame-parser fuzzer with clang's libFuzzer + ASan + UBSan and runs
# it for a bounded time (default 60 s). Not part of `make test`.
#   fuzz/run_fuzz.sh [SECONDS] [BUILD_DIR]
# Needs clang and libclang-rt-14-dev (scripts/debian-packages.txt).
set -eu
SECONDS_TO_RUN=${1:-60}
OUT=${2:-/tmp/omni_fuzz}
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$HERE/..
CXX=${CXX_FUZZ:-clang++}
mkdir -p "$OUT/corpus"
"$CXX" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$SRC/omni_protocol/include" \
  "$HERE/fuzz_frame_parser.cpp" "$SRC/omni_protocol/src/parser.cpp" "$SRC/omni_protocol/src/protocol.cpp" \
  -o "$OUT/fuzz_frame_parser"
# Seed corpus: valid frames of every type, made by the protocol code itself.
cat > "$OUT/make_seeds.cpp" <<'CPP'
#include <cstdio>
#include <string>
#include "omni_protocol/protocol.hpp"
using namespace omni::protocol;
template <class M> void seed(const char* dir, const char* name, const M& m) {
  WireFrame w; encodeMessage(m, 1, w);
  std::FILE* f = std::fopen((std::string(dir) + "/" + name).c_str(), "wb");
  std::fwrite(w.bytes.data(), 1, w.size, f); std::fwrite(w.bytes.data(), 1, w.size, f); std::fclose(f);
}
int main(int, char** argv) {
  seed(argv[1], "hello", HelloMsg{}); seed(argv[1], "speeds", SetSpeedsMsg{}); seed(argv[1], "gains", SetGainsMsg{});
  seed(argv[1], "hb", HeartbeatMsg{}); seed(argv[1], "info", InfoMsg{}); seed(argv[1], "telemetry", TelemetryMsg{});
  seed(argv[1], "status", StatusMsg{}); seed(argv[1], "echo", HeartbeatEchoMsg{}); seed(argv[1], "ack", AckMsg{});
}
CPP
"$CXX" -std=c++17 -O1 -I"$SRC/omni_protocol/include" "$OUT/make_seeds.cpp" "$SRC/omni_protocol/src/protocol.cpp" \
  -o "$OUT/make_seeds"
"$OUT/make_seeds" "$OUT/corpus"
cd "$OUT"
./fuzz_frame_parser -max_total_time="$SECONDS_TO_RUN" -max_len=4096 -print_final_stats=1 corpus 2>&1 | tee fuzz.log | tail -25
