#!/usr/bin/env bash
# Builds the libFuzzer harness of the FC2D reader with clang++-14 (libFuzzer + ASan + UBSan)
# and runs it for SECONDS (default 60) on a corpus seeded from tests/data/fc2d and
# tests/fuzz/regressions. Crash inputs land in build/fuzz/artifacts/; copy each one into
# tests/fuzz/regressions/ once fixed, where the io tests replay them.
#   usage: scripts/fuzz-fc2d.sh [SECONDS] [extra libFuzzer flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
cxx=${CXX_FUZZ:-clang++-14}
out=build/fuzz
mkdir -p "$out/corpus" "$out/artifacts"

"$cxx" -std=c++20 -O1 -g -fno-omit-frame-pointer \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Iinclude -isystem /usr/include/eigen3 \
  tests/fuzz/fc2d_reader_fuzzer.cpp -o "$out/fc2d_reader_fuzzer"

seeds=(tests/data/fc2d/*.dat)
for f in tests/fuzz/regressions/*; do
  [[ -f "$f" && "$(basename "$f")" != README.md ]] && seeds+=("$f")
done
cp -n "${seeds[@]}" "$out/corpus/" 2>/dev/null || true

exec "$out/fc2d_reader_fuzzer" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict=tests/fuzz/fc2d.dict -artifact_prefix="$out/artifacts/" -print_final_stats=1 "$@" "$out/corpus"
