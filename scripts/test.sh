#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the whole test suite (a smoke run of the
# benchmark binary included: benchmarks/CMakeLists.txt), then builds and runs the suite again with
# GCC -march=native -ffp-contract=fast, and last with Clang under AddressSanitizer +
# UndefinedBehaviorSanitizer.
# Exits non-zero on the first failure.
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
echo "== Release: $(( $(date +%s) - start )) s"

# The physics must not depend on the compiler or its flags (docs/decisions.md): the whole suite
# again with GCC at -march=native -ffp-contract=fast, then with Clang (under the sanitizers, below).
# Benchmarks, examples and programs are left out of both builds: they add compile time and no
# physics check (the demo mill's first steps are in tests/physics/build_independence). The
# -march=native build also leaves out the compile-time API checks (self-contained headers, ODR
# program, compile-fail tests: CDBCM_BUILD_API_CHECKS), which the same GCC passed in Release; the
# Clang build keeps the compile-fail tests, as their diagnostics are Clang's own.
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
echo "== Clang build with AddressSanitizer + UndefinedBehaviorSanitizer"
# One build for two checks: Clang's (the physics does not depend on the compiler; its compile-fail
# diagnostics are its own) and the sanitizers'. Clang 14 compiles the sanitized units in about
# half the CPU time of GCC 12 (tests/physics/drum.test.cpp: 90 s against 167 s at -O1 -g1), and a
# separate Clang Release build of the whole suite cost another 11-13 min (docs/performance.md, "CI
# build time"). -O1 -g1 instead of RelWithDebInfo's -O2 -g: the stack traces keep their file:line
# (-g1 has the line tables) and -fno-omit-frame-pointer stays (cmake/cdbcm_dev.cmake). The
# self-contained-header and ODR checks stay in the Release build (same libstdc++, compile-only).
cmake -S . -B build/clang-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DCDBCM_WARNINGS_AS_ERRORS=ON -DCDBCM_SANITIZE=ON \
  -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF -DCDBCM_BUILD_APPS=OFF >/dev/null
cmake --build build/clang-asan -j "$jobs"
echo "== Clang + sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/clang-asan -j "$jobs" --output-on-failure --timeout 1800 -LE consumers \
  -E "cascading flow with a stable angle"
# Left out under the sanitizers: a 2-revolution drum run (minutes in Release, too slow here).
echo "== Clang + sanitizers: $(( $(date +%s) - phase_start )) s"

echo "== all tests passed in $(( $(date +%s) - start )) s"
