# Script mode: runs PROGRAM with ARGS (arguments separated by @@, since a ; would not survive
# the -D of the command line) and checks its exit status (STATUS) and that its
# standard output and error together match REGEX. CTest alone can check only a regex or "failed",
# not the status 2 that the command-line convention promises for a mistake (apps/common/cli.hpp).
string(REPLACE "@@" ";" ARGS "${ARGS}")
execute_process(COMMAND "${PROGRAM}" ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 60)
set(all "${out}${err}")
if(NOT rc STREQUAL "${STATUS}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit status ${rc}, expected ${STATUS}\n${all}")
endif()
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: output does not match '${REGEX}'\n${all}")
endif()
message(STATUS "${PROGRAM} ${ARGS}: status ${rc}\n${all}")
