# cdbcm-fc2d --start DIR starts each FILE from DIR/<name>.start.txt: a problem started from its own
# solution is solved in 0 sweeps, a start file of the wrong length or a missing one is refused,
# naming the file, with exit status 1.
# Usage: cmake -DPROGRAM=<cdbcm-fc2d> -DFILE=<FC2D file> -DOUT=<directory> -P check_fc2d_start.cmake
file(REMOVE_RECURSE "${OUT}")
get_filename_component(name "${FILE}" NAME_WE)
execute_process(COMMAND "${PROGRAM}" --tolerance 1e-8 --solution-out "${OUT}/solution" "${FILE}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "solving ${FILE}: exit status ${status}\n${out}\n${err}")
endif()
if(NOT out MATCHES "${name} +[0-9]+ +([0-9]+) ")
  message(FATAL_ERROR "no result row for ${name}:\n${out}")
endif()
if(CMAKE_MATCH_1 EQUAL 0)
  message(FATAL_ERROR "${name} was solved in 0 sweeps from r = 0: the test below would not test anything")
endif()
file(MAKE_DIRECTORY "${OUT}/start")
file(COPY_FILE "${OUT}/solution/${name}.r.txt" "${OUT}/start/${name}.start.txt")
execute_process(COMMAND "${PROGRAM}" --tolerance 1e-8 --start "${OUT}/start" "${FILE}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "${name} +[0-9]+ +0 ")
  message(FATAL_ERROR "started from its solution, ${name} should take 0 sweeps (status ${status}):\n${out}\n${err}")
endif()
file(WRITE "${OUT}/short/${name}.start.txt" "1\n0\n")
execute_process(COMMAND "${PROGRAM}" --start "${OUT}/short" "${FILE}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "${name}.start.txt.*has 2 values, the problem needs 2 nc")
  message(FATAL_ERROR "a short start file should be refused by name (status ${status}):\n${err}")
endif()
execute_process(COMMAND "${PROGRAM}" --start "${OUT}/none" "${FILE}"
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "none/${name}.start.txt.*cannot open")
  message(FATAL_ERROR "a missing start file should be refused by name (status ${status}):\n${err}")
endif()
