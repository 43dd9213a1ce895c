cmake_minimum_required(VERSION 3.23...3.28)
project(cdbcm VERSION 0.1.0 DESCRIPTION "2D Contact Dynamics with the Bonded Cell Method" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Every option defaults to ON only when cdbcm is the top-level project, so that
# add_subdirectory() and FetchContent from a parent build nothing but the library.
option(CDBCM_BUILD_TESTS "Build the cdbcm test suite" ${PROJECT_IS_TOP_LEVEL})
option(CDBCM_BUILD_BENCHMARKS "Build the cdbcm_bench Google Benchmark binary" ${PROJECT_IS_TOP_LEVEL})
option(CDBCM_BUILD_EXAMPLES "Build the example programs and tools" ${PROJECT_IS_TOP_LEVEL})
option(CDBCM_BUILD_APPS "Build the command-line programs (cdbcm-fc2d, cdbcm-mill)" ${PROJECT_IS_TOP_LEVEL})
option(CDBCM_INSTALL "Generate the install and package-config rules" ${PROJECT_IS_TOP_LEVEL})
# The compile-time checks of the public API that do not depend on the flags: a translation unit
# per public header, the two-unit ODR program and the compile-fail tests. CI's extra builds
# (-march=native, sanitizers) turn them off; they would repeat the Release build's (scripts/test.sh).
option(CDBCM_BUILD_API_CHECKS "Build the self-contained-header, ODR and compile-fail checks with the tests" ON)
option(CDBCM_SANITIZE "Build tests/examples with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CDBCM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in cdbcm's own targets" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
# OpenMP is optional: only the parallel sweep order (solver/sweep/partitioned.hpp) uses it, through
# pragmas that vanish without it (same results, one thread). A program that wants its parts swept
# on several threads links cdbcm::openmp in a build tree (add_subdirectory, FetchContent), or
# OpenMP::OpenMP_CXX next to cdbcm::cdbcm with an installed package.
find_package(OpenMP COMPONENTS CXX)

add_library(cdbcm INTERFACE)
add_library(cdbcm::cdbcm ALIAS cdbcm)
target_compile_features(cdbcm INTERFACE cxx_std_20)
target_link_libraries(cdbcm INTERFACE Eigen3::Eigen Boost::headers)
if(OpenMP_CXX_FOUND)
  add_library(cdbcm_openmp INTERFACE)
  add_library(cdbcm::openmp ALIAS cdbcm_openmp)
  target_link_libraries(cdbcm_openmp INTERFACE cdbcm OpenMP::OpenMP_CXX)
endif()
file(GLOB_RECURSE CDBCM_PUBLIC_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/cdbcm/*.hpp")
target_sources(cdbcm INTERFACE
  FILE_SET HEADERS BASE_DIRS "${PROJECT_SOURCE_DIR}/include" FILES ${CDBCM_PUBLIC_HEADERS})

if(CDBCM_INSTALL)
  install(TARGETS cdbcm EXPORT cdbcmTargets FILE_SET HEADERS)
  install(EXPORT cdbcmTargets NAMESPACE cdbcm:: DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/cdbcm)
  configure_package_config_file(cmake/cdbcmConfig.cmake.in
    "${PROJECT_BINARY_DIR}/cdbcmConfig.cmake"
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/cdbcm)
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/cdbcmConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/cdbcmConfig.cmake" "${PROJECT_BINARY_DIR}/cdbcmConfigVersion.cmake"
    DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/cdbcm)
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  include(cmake/cdbcm_dev.cmake)
endif()

if(CDBCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDBCM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# Before both folders: the CLI11 target it imports must be visible to the programs and examples.
if(CDBCM_BUILD_EXAMPLES OR CDBCM_BUILD_APPS)
  include(cmake/cdbcm_cli.cmake)
endif()
if(CDBCM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CDBCM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(PROJECT_IS_TOP_LEVEL)
  include(cmake/cdbcm_docs.cmake)
endif()
