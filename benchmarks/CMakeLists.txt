find_package(benchmark REQUIRED)

# One binary, every case registered: benchmarks/<module>/*.bench.cpp mirrors include/cdbcm/.
file(GLOB_RECURSE CDBCM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.bench.cpp")
add_executable(cdbcm_bench ${CDBCM_BENCH_SOURCES})
target_link_libraries(cdbcm_bench PRIVATE cdbcm_dev benchmark::benchmark_main)
target_compile_definitions(cdbcm_bench PRIVATE CDBCM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  CDBCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
