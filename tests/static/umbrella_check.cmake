# Fails when a public header under include/cdbcm/ (detail/ excluded) is not included by the
# umbrella header, or when the umbrella reaches into a detail/ header. The umbrella's list is
# kept by hand on purpose; this script is what keeps the hand-kept list complete.
#
# Usage: cmake -DCDBCM_INCLUDE_DIR=<repo>/include -P umbrella_check.cmake
if(NOT CDBCM_INCLUDE_DIR)
  message(FATAL_ERROR "umbrella_check.cmake: pass -DCDBCM_INCLUDE_DIR=<repo>/include")
endif()
set(umbrella "${CDBCM_INCLUDE_DIR}/cdbcm/cdbcm.hpp")
if(NOT EXISTS "${umbrella}")
  message(FATAL_ERROR "umbrella header ${umbrella} does not exist")
endif()
file(READ "${umbrella}" umbrella_text)

file(GLOB_RECURSE headers RELATIVE "${CDBCM_INCLUDE_DIR}" "${CDBCM_INCLUDE_DIR}/cdbcm/*.hpp")
list(SORT headers)
set(missing "")
foreach(header IN LISTS headers)
  if(header MATCHES "/detail/" OR header STREQUAL "cdbcm/cdbcm.hpp")
    continue()
  endif()
  string(FIND "${umbrella_text}" "#include \"${header}\"" position)
  if(position EQUAL -1)
    list(APPEND missing "${header}")
  endif()
endforeach()

if(umbrella_text MATCHES "#include \"cdbcm/[^\"]*/detail/")
  message(FATAL_ERROR "cdbcm/cdbcm.hpp includes a detail/ header; users never include those")
endif()
if(missing)
  list(JOIN missing "\n  " missing_text)
  message(FATAL_ERROR "public headers missing from cdbcm/cdbcm.hpp:\n  ${missing_text}")
endif()
message(STATUS "cdbcm/cdbcm.hpp includes every public header")
