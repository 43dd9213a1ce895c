# Development-only settings: warnings, determinism flags and sanitizers live on an
# internal INTERFACE target that tests, benchmarks and examples link. The library
# target itself carries no compile flags.
add_library(cdbcm_dev INTERFACE)
target_link_libraries(cdbcm_dev INTERFACE cdbcm::cdbcm)
# Scene builders shared by tests, benchmarks and examples; not installed.
target_include_directories(cdbcm_dev INTERFACE ${PROJECT_SOURCE_DIR}/scenarios)
# Floating-point contraction of the project's own builds. "off" (the default) keeps trajectories
# bitwise reproducible across machines: no fused multiply-add is formed behind the code's back.
# CI also builds with "fast" (and -march=native) to check that the physics does not depend on it
# (tests/physics/build_independence.test.cpp, docs/decisions.md).
set(CDBCM_FP_CONTRACT "off" CACHE STRING "Floating-point contraction of cdbcm's own targets: off, on or fast")
set_property(CACHE CDBCM_FP_CONTRACT PROPERTY STRINGS off on fast)
if(NOT CDBCM_FP_CONTRACT MATCHES "^(off|on|fast)$")
  message(FATAL_ERROR "CDBCM_FP_CONTRACT: '${CDBCM_FP_CONTRACT}' is not one of off, on, fast")
endif()
target_compile_options(cdbcm_dev INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=${CDBCM_FP_CONTRACT})
# What the programs write into their manifests: the contraction and the extra compiler flags.
target_compile_definitions(cdbcm_dev INTERFACE CDBCM_BUILD_FP_CONTRACT="${CDBCM_FP_CONTRACT}"
                                               CDBCM_BUILD_CXX_FLAGS="${CMAKE_CXX_FLAGS}")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "march=native|mavx512")
  # Eigen 3.4's AVX-512 kernels warn -Wmaybe-uninitialized under GCC 12 (in Eigen's own headers,
  # PacketMath.h): a false positive of the compiler on code that is not ours.
  target_compile_options(cdbcm_dev INTERFACE -Wno-maybe-uninitialized)
endif()
if(CDBCM_WARNINGS_AS_ERRORS)
  target_compile_options(cdbcm_dev INTERFACE -Werror)
endif()
if(CDBCM_SANITIZE)
  target_compile_options(cdbcm_dev INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(cdbcm_dev INTERFACE -fsanitize=address,undefined)
endif()
