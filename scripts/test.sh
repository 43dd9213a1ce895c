#!/usr/bin/env bash
# Installs dependencies, builds cdbcm in Release and runs the whole test suite (a smoke run of the
# benchmark binary included: benchmarks/CMakeLists.txt), then runs the suite again built with GCC
# -march=native -ffp-contract=fast, and last built with Clang under AddressSanitizer +
# UndefinedBehaviorSanitizer. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

scripts/install-deps.sh

start=$(date +%s)
mkdir -p build

# The physics must not depend on the compiler or its flags (docs/decisions.md): the whole suite
# again with GCC at -march=native -ffp-contract=fast, and with Clang. Benchmarks, examples and
# programs are left out of both builds: they add compile time and no physics check (the demo
# mill's first steps are in tests/physics/build_independence). The -march=native build also leaves
# out the compile-time API checks (self-contained headers, ODR program, compile-fail tests:
# CDBCM_BUILD_API_CHECKS), which the same GCC passed in Release.
#
# The Clang build is also the sanitizer build: one build for two checks, Clang's (the physics does
# not depend on the compiler; its compile-fail diagnostics are its own) and the sanitizers'. Clang
# 14 compiles the sanitized units in about half the CPU time of GCC 12 (tests/physics/drum.test.cpp:
# 90 s against 167 s at -O1 -g1), and a separate Clang Release build of the whole suite cost another
# 11-13 min (docs/performance.md, "CI build time"). -O1 -g1 instead of RelWithDebInfo's -O2 -g: the
# stack traces keep their file:line (-g1 has the line tables) and -fno-omit-frame-pointer stays
# (cmake/cdbcm_dev.cmake). The self-contained-header and ODR checks stay in the Release build (same
# libstdc++, compile-only).
echo "== configure: Release, GCC -march=native -ffp-contract=fast, Clang + ASan + UBSan"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCDBCM_WARNINGS_AS_ERRORS=ON >/dev/null
cmake -S . -B build/native -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native -DCDBCM_FP_CONTRACT=fast \
  -DCDBCM_WARNINGS_AS_ERRORS=ON -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF \
  -DCDBCM_BUILD_APPS=OFF -DCDBCM_BUILD_API_CHECKS=OFF >/dev/null
cmake -S . -B build/clang-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DCDBCM_WARNINGS_AS_ERRORS=ON -DCDBCM_SANITIZE=ON \
  -DCDBCM_BUILD_BENCHMARKS=OFF -DCDBCM_BUILD_EXAMPLES=OFF -DCDBCM_BUILD_APPS=OFF >/dev/null

# The two extra builds compile in the background at lower priority while the Release build and its
# tests run: a build keeps both cores busy only about 84 % of its time (the last units of a target
# compile alone, links and the tests' tails run on one core), and the lower-priority builds take
# those idle moments (docs/performance.md, "CI build time"). Their output goes to a log, printed if
# they fail.
# Each in a session of its own (setsid), so that a failure elsewhere stops it with its compilers.
# A new session is also a new scheduling group of the kernel (autogroup), among which CPU time is
# shared evenly whatever the processes' nice values: the group's own nice is set as well.
background_pids=()
stop_background_builds() {
  for pid in "${background_pids[@]}"; do kill -- "-$pid" 2>/dev/null || true; done
}
trap stop_background_builds EXIT
trap 'exit 130' INT TERM
background_build() {  # name nice-level
  setsid bash -c 'echo "$1" >/proc/self/autogroup 2>/dev/null || true; exec nice -n "$1" cmake --build "build/$2" -j "$3"' \
    background "$2" "$1" "$jobs" >"build/$1.build.log" 2>&1 &
  background_pids+=("$!")
}
finish_background_build() {  # name pid
  if ! wait "$2"; then
    echo "== $1 build FAILED; its log (build/$1.build.log) ends with:"
    tail -n 60 "build/$1.build.log"
    exit 1
  fi
  echo "== $1 build done ($(( $(date +%s) - start )) s since the start)"
}
background_build native 10
native_pid=$!
background_build clang-asan 19
clang_pid=$!

echo "== Release build"
cmake --build build/release -j "$jobs"
echo "== Release tests"
ctest --test-dir build/release -j "$jobs" --output-on-failure --timeout 900
echo "== Release: $(( $(date +%s) - start )) s since the start"

finish_background_build native "$native_pid"
echo "== GCC -march=native -ffp-contract=fast tests"
ctest --test-dir build/native -j "$jobs" --output-on-failure --timeout 900 -LE consumers
echo "== GCC -march=native -ffp-contract=fast: $(( $(date +%s) - start )) s since the start"

finish_background_build clang-asan "$clang_pid"
echo "== Clang + sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/clang-asan -j "$jobs" --output-on-failure --timeout 1800 -LE consumers \
  -E "cascading flow with a stable angle"
# Left out under the sanitizers: a 2-revolution drum run (minutes in Release, too slow here).
echo "== Clang + sanitizers: $(( $(date +%s) - start )) s since the start"

echo "== all tests passed in $(( $(date +%s) - start )) s"
