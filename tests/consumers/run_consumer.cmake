# Script mode: MODE (installed|subdirectory), CDBCM_SOURCE, WORK_DIR, CXX.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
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
