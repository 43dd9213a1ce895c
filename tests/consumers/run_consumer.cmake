# Script mode: MODE (installed|subdirectory|install_without_build), CDBCM_SOURCE, WORK_DIR, CXX.
#   installed              configure cdbcm with only the library, install, find_package, build
#   subdirectory           add_subdirectory(cdbcm) from the consumer project
#   install_without_build  the README's sequence as a user types it: configure with the default
#                          options, `cmake --install` with nothing built, then the README's CMake
#                          lines and C++ snippet (section "Using it from CMake") built and run
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(consumer "${CMAKE_CURRENT_LIST_DIR}/project")
if(MODE STREQUAL "installed")
  set(prefix "${WORK_DIR}/prefix")
  run(${CMAKE_COMMAND} -S "${CDBCM_SOURCE}" -B "${WORK_DIR}/cdbcm-build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_INSTALL_PREFIX=${prefix} -DCDBCM_BUILD_TESTS=OFF -DCDBCM_BUILD_BENCHMARKS=OFF
      -DCDBCM_BUILD_EXAMPLES=OFF -DCDBCM_BUILD_APPS=OFF -DCDBCM_INSTALL=ON)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/cdbcm-build")
  run(${CMAKE_COMMAND} -S "${consumer}" -B "${WORK_DIR}/consumer-build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${prefix} -DCONSUMER_MODE=installed)
elseif(MODE STREQUAL "install_without_build")
  set(prefix "${WORK_DIR}/prefix")
  run(${CMAKE_COMMAND} -S "${CDBCM_SOURCE}" -B "${WORK_DIR}/cdbcm-build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_INSTALL_PREFIX=${prefix})
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/cdbcm-build")
  foreach(file include/cdbcm/simulation.hpp share/cmake/cdbcm/cdbcmConfig.cmake
          share/cmake/cdbcm/cdbcmConfigVersion.cmake share/cmake/cdbcm/cdbcmTargets.cmake)
    if(NOT EXISTS "${prefix}/${file}")
      message(FATAL_ERROR "cmake --install without a build did not install ${file}")
    endif()
  endforeach()
  # The programs were not built, so none is installed (they install once built).
  file(GLOB programs "${prefix}/bin/*")
  if(programs)
    message(FATAL_ERROR "programs installed without being built: ${programs}")
  endif()
  # The consumer is the README's own text, so that the README cannot drift from what works.
  file(READ "${CDBCM_SOURCE}/README.md" readme)
  string(FIND "${readme}" "## Using it from CMake" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "README.md has no section 'Using it from CMake'")
  endif()
  string(SUBSTRING "${readme}" ${at} -1 readme)
  string(REGEX MATCH "```cmake\n([^`]*)```" _ "${readme}")
  set(cmake_lines "${CMAKE_MATCH_1}")
  string(REGEX MATCH "```cpp\n([^`]*)```" _ "${readme}")
  set(cpp_lines "${CMAKE_MATCH_1}")
  if(NOT cmake_lines OR NOT cpp_lines)
    message(FATAL_ERROR "README.md 'Using it from CMake' lacks its cmake or cpp block")
  endif()
  set(consumer "${WORK_DIR}/readme")
  file(WRITE "${consumer}/CMakeLists.txt"
       "cmake_minimum_required(VERSION 3.23)\nproject(readme_consumer LANGUAGES CXX)\n"
       "add_executable(my_target main.cpp)\n${cmake_lines}")
  file(WRITE "${consumer}/main.cpp" "${cpp_lines}")
  run(${CMAKE_COMMAND} -S "${consumer}" -B "${WORK_DIR}/consumer-build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCMAKE_PREFIX_PATH=${prefix})
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build")
  run("${WORK_DIR}/consumer-build/my_target")
  message(STATUS "README snippet ran: ${out}")
  return()
elseif(MODE STREQUAL "subdirectory")
  run(${CMAKE_COMMAND} -S "${consumer}" -B "${WORK_DIR}/consumer-build" -DCMAKE_CXX_COMPILER=${CXX}
      -DCONSUMER_MODE=subdirectory -DCDBCM_SOURCE=${CDBCM_SOURCE})
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build")
run("${WORK_DIR}/consumer-build/consumer")
# A parent project must get nothing but the library: no cdbcm test, benchmark or example targets.
if(MODE STREQUAL "subdirectory")
  file(GLOB leaked "${WORK_DIR}/consumer-build/cdbcm/tests" "${WORK_DIR}/consumer-build/cdbcm/benchmarks"
       "${WORK_DIR}/consumer-build/cdbcm/examples")
  if(leaked)
    message(FATAL_ERROR "add_subdirectory(cdbcm) built more than the library: ${leaked}")
  endif()
endif()
