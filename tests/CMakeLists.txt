find_package(doctest REQUIRED)
include(doctest)

# One test binary per module folder (tests/<module>/*.test.cpp mirrors include/cdbcm/<module>/),
# every doctest case registered with CTest on its own.
file(GLOB CDBCM_TEST_MODULES LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(module IN LISTS CDBCM_TEST_MODULES)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${module}" OR module STREQUAL "support"
     OR module STREQUAL "consumers"
     OR module STREQUAL "data" OR module STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.test.cpp")
  if(NOT sources)
    continue()
  endif()
  set(target cdbcm_test_${module})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/support/doctest_main.cpp ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${target} PRIVATE cdbcm_dev doctest::doctest)
  target_compile_definitions(${target} PRIVATE
    CDBCM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    CDBCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  doctest_discover_tests(${target} TEST_PREFIX "${module}/" PROPERTIES LABELS ${module})
endforeach()

add_subdirectory(consumers)

# FC2D end to end: cdbcm-fc2d solves the Siconos suite and writes its impulses, then the
# independent checker (../shared/tools/fc2d_check.py beside the checkout, numpy + scipy)
# recomputes every error.
if(CDBCM_BUILD_APPS)
  file(GLOB CDBCM_FC2D_FILES "${PROJECT_SOURCE_DIR}/tests/data/fc2d/*.dat")
  set(CDBCM_FC2D_SOLUTIONS "${CMAKE_CURRENT_BINARY_DIR}/fc2d_solutions")
  add_test(NAME fc2d/solve_suite
           COMMAND cdbcm-fc2d --solution-out "${CDBCM_FC2D_SOLUTIONS}" ${CDBCM_FC2D_FILES})
  set_tests_properties(fc2d/solve_suite PROPERTIES FIXTURES_SETUP fc2d_solutions LABELS fc2d)
  set(CDBCM_FC2D_CHECKER "${PROJECT_SOURCE_DIR}/../shared/tools/fc2d_check.py" CACHE FILEPATH
      "Independent FC2D solution checker")
  find_program(CDBCM_PYTHON3 NAMES python3 HINTS /usr/bin)
  if(CDBCM_PYTHON3 AND EXISTS "${CDBCM_FC2D_CHECKER}")
    add_test(NAME fc2d/independent_check
             COMMAND "${CDBCM_PYTHON3}" "${CDBCM_FC2D_CHECKER}" "${CDBCM_FC2D_SOLUTIONS}" ${CDBCM_FC2D_FILES})
    set_tests_properties(fc2d/independent_check PROPERTIES FIXTURES_REQUIRED fc2d_solutions LABELS fc2d)
  endif()
  # A file the reader rejects must make the program fail, with its message on stderr.
  add_test(NAME fc2d/unreadable_file_fails
           COMMAND cdbcm-fc2d "${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/invalid_huge_nc.dat")
  set_tests_properties(fc2d/unreadable_file_fails PROPERTIES WILL_FAIL TRUE LABELS fc2d)
  add_test(NAME fc2d/help COMMAND cdbcm-fc2d --help)
  set_tests_properties(fc2d/help PROPERTIES PASS_REGULAR_EXPRESSION "usage: cdbcm-fc2d" LABELS fc2d)
endif()

# libFuzzer harness of the FC2D reader: built only by clang; the CTest case replays the
# regression inputs and the data files once (scripts/fuzz-fc2d.sh runs the real campaign).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_executable(cdbcm_fuzz_fc2d_reader "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fc2d_reader_fuzzer.cpp")
  target_link_libraries(cdbcm_fuzz_fc2d_reader PRIVATE cdbcm_dev)
  target_compile_options(cdbcm_fuzz_fc2d_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(cdbcm_fuzz_fc2d_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  file(GLOB CDBCM_FUZZ_INPUTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/*.dat"
       "${PROJECT_SOURCE_DIR}/tests/data/fc2d/*.dat")
  add_test(NAME fuzz/fc2d_reader_replay COMMAND cdbcm_fuzz_fc2d_reader ${CDBCM_FUZZ_INPUTS})
  set_tests_properties(fuzz/fc2d_reader_replay PROPERTIES LABELS fuzz)
endif()
