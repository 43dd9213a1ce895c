#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the whole test suite, then
# builds and runs the suite again under AddressSanitizer + UndefinedBehaviorSanitizer,
# and smoke-runs the benchmark binary. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

scripts/install-deps.sh

start=$(date +%s)
echo "== Release build"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCDBCM_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build/release -j "$jobs"
echo "== Release tests"
ctest --test-dir build/release -j "$jobs" --output-on-failure --timeout 900

echo "== Benchmark smoke run"
# Every case runs once, except the whole-scene studies with fixed iteration counts (the
# parallel-sweep comparison, the 1e5-cell scaling step, bonded versus welded cells): minutes
# each, they are run as docs/performance.md says, not in CI.
heavy='parallel_sweep|scaling/7000|compare_cells'
build/release/benchmarks/cdbcm_bench --benchmark_min_time=0.001 --benchmark_filter="-$heavy" >/dev/null
echo "cdbcm_bench: every registered case ran but the $(build/release/benchmarks/cdbcm_bench \
  --benchmark_list_tests --benchmark_filter="$heavy" | wc -l) whole-scene studies ($heavy)"

echo "== Sanitizer build (ASan + UBSan)"
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCDBCM_SANITIZE=ON \
  -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF -DCDBCM_BUILD_APPS=OFF >/dev/null
cmake --build build/asan -j "$jobs"
echo "== Sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --timeout 1800 -LE consumers \
  -E "cascading flow with a stable angle"  # a 2-revolution drum run: minutes in Release, too slow here

echo "== all tests passed in $(( $(date +%s) - start )) s"
