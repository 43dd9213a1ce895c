#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the whole test suite, then
# builds and runs the suite again with GCC -march=native -ffp-contract=fast and with Clang,
# then under AddressSanitizer + UndefinedBehaviorSanitizer,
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
echo "== Release: $(( $(date +%s) - start )) s"

# The physics must not depend on the compiler or its flags (docs/decisions.md): the whole suite
# again with GCC at -march=native -ffp-contract=fast, then with Clang. Benchmarks, examples and
# programs are left out of these two builds, as of the sanitizer build: they add compile time and
# no physics check (the demo mill's first steps are in tests/physics/build_independence). The
# -march=native build also leaves out the compile-time API checks (self-contained headers, ODR
# program, compile-fail tests: CDBCM_BUILD_API_CHECKS), which the same GCC passed in Release; the
# Clang build keeps them, as its compile-fail diagnostics are Clang's own.
phase_start=$(date +%s)
echo "== GCC -march=native -ffp-contract=fast build"
cmake -S . -B build/native -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native -DCDBCM_FP_CONTRACT=fast \
  -DCDBCM_WARNINGS_AS_ERRORS=ON -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF \
  -DCDBCM_BUILD_APPS=OFF -DCDBCM_BUILD_API_CHECKS=OFF >/dev/null
cmake --build build/native -j "$jobs"
echo "== GCC -march=native -ffp-contract=fast tests"
ctest --test-dir build/native -j "$jobs" --output-on-failure --timeout 900 -LE consumers
echo "== GCC -march=native -ffp-contract=fast: $(( $(date +%s) - phase_start )) s"

phase_start=$(date +%s)
echo "== Clang build"
cmake -S . -B build/clang -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DCDBCM_WARNINGS_AS_ERRORS=ON -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF \
  -DCDBCM_BUILD_APPS=OFF >/dev/null
cmake --build build/clang -j "$jobs"
echo "== Clang tests"
ctest --test-dir build/clang -j "$jobs" --output-on-failure --timeout 900 -LE consumers
echo "== Clang: $(( $(date +%s) - phase_start )) s"

phase_start=$(date +%s)
echo "== Sanitizer build (ASan + UBSan)"
# -O1 -g1 instead of RelWithDebInfo's -O2 -g: the sanitized units compile in about half the CPU
# time (voronoi.test.cpp 189 s -> 89 s), the stack traces keep their file:line (-g1 has the line
# tables) and -fno-omit-frame-pointer stays (cmake/cdbcm_dev.cmake); docs/performance.md, "CI
# build time". No API checks: the Release build ran them with the same compiler.
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DCDBCM_SANITIZE=ON -DCDBCM_BUILD_API_CHECKS=OFF \
  -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF -DCDBCM_BUILD_APPS=OFF >/dev/null
cmake --build build/asan -j "$jobs"
echo "== Sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --timeout 1800 -LE consumers \
  -E "cascading flow with a stable angle|build independence"
# Left out under the sanitizers: a 2-revolution drum run (minutes in Release, too slow here) and the
# build-independence scenes, which compare builds of the Release kind and run above three times.
echo "== Sanitizers: $(( $(date +%s) - phase_start )) s"

echo "== all tests passed in $(( $(date +%s) - start )) s"
