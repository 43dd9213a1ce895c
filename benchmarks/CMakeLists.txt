find_package(benchmark REQUIRED)

# One binary, every case registered: benchmarks/<module>/*.bench.cpp mirrors include/cdbcm/.
file(GLOB_RECURSE CDBCM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.bench.cpp")

# Side-by-side cases against Box2D 2.4 (benchmarks/compare/box2d_*.bench.cpp), built only when
# its CMake package is found (Debian/Ubuntu: libbox2d-dev; scripts/install-deps.sh --comparisons).
option(CDBCM_WITH_BOX2D "Build the Box2D comparison benchmarks if Box2D 2.4 is found" ON)
if(CDBCM_WITH_BOX2D)
  find_package(box2d 2.4 CONFIG QUIET)
endif()
if(CDBCM_WITH_BOX2D AND box2d_FOUND)
  message(STATUS "cdbcm_bench: Box2D ${box2d_VERSION} found, comparison benchmarks built")
else()
  list(FILTER CDBCM_BENCH_SOURCES EXCLUDE REGEX "/compare/box2d_[^/]*\\.bench\\.cpp$")
  message(STATUS "cdbcm_bench: Box2D comparison benchmarks not built (Box2D 2.4 not found or CDBCM_WITH_BOX2D=OFF)")
endif()

add_executable(cdbcm_bench ${CDBCM_BENCH_SOURCES})
target_link_libraries(cdbcm_bench PRIVATE cdbcm_dev benchmark::benchmark_main)
target_compile_definitions(cdbcm_bench PRIVATE CDBCM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  CDBCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The parallel sweep order's cases run on OpenMP threads when OpenMP is found (cdbcm::openmp).
if(TARGET cdbcm::openmp)
  target_link_libraries(cdbcm_bench PRIVATE cdbcm::openmp)
endif()
if(CDBCM_WITH_BOX2D AND box2d_FOUND)
  # Imported target: its include directory is a SYSTEM one, so Box2D's headers do not warn.
  target_link_libraries(cdbcm_bench PRIVATE box2d::box2d)
  target_compile_definitions(cdbcm_bench PRIVATE CDBCM_HAVE_BOX2D=1)
endif()

# Whole mill steps timed by stage (docs/performance.md, "Rigid fragments"): not a Google Benchmark
# case, since one step of the full-scale sample takes seconds and the sample minutes to build.
add_executable(cdbcm_mill_steps ${CMAKE_CURRENT_SOURCE_DIR}/mill_steps.cpp)
target_link_libraries(cdbcm_mill_steps PRIVATE cdbcm_dev)
if(TARGET cdbcm::openmp)
  target_link_libraries(cdbcm_mill_steps PRIVATE cdbcm::openmp)  # numerics.sweep=partitioned
endif()

# Smoke run in the test suite: every registered case runs once (at least 1 ms of timing), except
# the whole-scene studies with fixed iteration counts (the parallel-sweep comparison, the 1e5-cell
# scaling step, bonded versus welded cells), minutes each, run as docs/performance.md says. About
# 110 s on one core, most of it building the packings: a high COST makes CTest start it among the
# first (after the fixtures' setups), so that it runs beside the other tests, not after them.
if(CDBCM_BUILD_TESTS)
  add_test(NAME benchmarks/smoke_run
           COMMAND cdbcm_bench --benchmark_min_time=0.001 "--benchmark_filter=-parallel_sweep|scaling/7000|prefetch/7000|compare_cells")
  set_tests_properties(benchmarks/smoke_run PROPERTIES LABELS benchmarks COST 1000 TIMEOUT 900)
endif()
