find_package(doctest REQUIRED)
include(doctest)

# One test binary per module folder (tests/<module>/*.test.cpp mirrors include/cdbcm/<module>/),
# every doctest case registered with CTest on its own.
file(GLOB CDBCM_TEST_MODULES LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(module IN LISTS CDBCM_TEST_MODULES)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${module}" OR module STREQUAL "support"
     OR module STREQUAL "consumers")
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
