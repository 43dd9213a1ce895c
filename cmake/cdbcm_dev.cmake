# Development-only settings: warnings, determinism flags and sanitizers live on an
# internal INTERFACE target that tests, benchmarks and examples link. The library
# target itself carries no compile flags.
add_library(cdbcm_dev INTERFACE)
target_link_libraries(cdbcm_dev INTERFACE cdbcm::cdbcm)
# Scene builders shared by tests, benchmarks and examples; not installed.
target_include_directories(cdbcm_dev INTERFACE ${PROJECT_SOURCE_DIR}/scenarios)
target_compile_options(cdbcm_dev INTERFACE
  -Wall -Wextra -Wpedantic
  # Bitwise-reproducible trajectories: no fused multiply-add contraction.
  -ffp-contract=off)
if(CDBCM_WARNINGS_AS_ERRORS)
  target_compile_options(cdbcm_dev INTERFACE -Werror)
endif()
if(CDBCM_SANITIZE)
  target_compile_options(cdbcm_dev INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(cdbcm_dev INTERFACE -fsanitize=address,undefined)
endif()
