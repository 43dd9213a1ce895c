# Fails when a public header under include/cdbcm/<module>/ (detail/ excluded) is not included by
# its module header cdbcm/<module>.hpp, when a module header or another top-level header is not
# included by the umbrella header cdbcm/cdbcm.hpp, or when one of them reaches into a detail/
# header. The lists are kept by hand on purpose; this script is what keeps them complete.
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

# A header cdbcm/<module>/.../x.hpp must be included by its module header cdbcm/<module>.hpp;
# the module headers and the other top-level headers by cdbcm/cdbcm.hpp.
file(GLOB_RECURSE headers RELATIVE "${CDBCM_INCLUDE_DIR}" "${CDBCM_INCLUDE_DIR}/cdbcm/*.hpp")
list(SORT headers)
set(missing "")
foreach(header IN LISTS headers)
  if(header MATCHES "/detail/" OR header STREQUAL "cdbcm/cdbcm.hpp")
    continue()
  endif()
  if(header MATCHES "^cdbcm/([a-z_]+)/")
    set(includer "cdbcm/${CMAKE_MATCH_1}.hpp")
  else()
    set(includer "cdbcm/cdbcm.hpp")
  endif()
  if(NOT EXISTS "${CDBCM_INCLUDE_DIR}/${includer}")
    list(APPEND missing "${header} (there is no module header ${includer})")
    continue()
  endif()
  file(READ "${CDBCM_INCLUDE_DIR}/${includer}" includer_text)
  string(FIND "${includer_text}" "#include \"${header}\"" position)
  if(position EQUAL -1)
    list(APPEND missing "${header} (from ${includer})")
  endif()
  if(NOT includer STREQUAL "cdbcm/cdbcm.hpp" AND includer_text MATCHES "#include \"cdbcm/[^\"]*/detail/")
    message(FATAL_ERROR "${includer} includes a detail/ header; users never include those")
  endif()
endforeach()

if(umbrella_text MATCHES "#include \"cdbcm/[^\"]*/detail/")
  message(FATAL_ERROR "cdbcm/cdbcm.hpp includes a detail/ header; users never include those")
endif()
if(missing)
  list(JOIN missing "\n  " missing_text)
  message(FATAL_ERROR "public headers missing from their module or umbrella header:\n  ${missing_text}")
endif()
message(STATUS "every public header is in its module header, every module header in cdbcm/cdbcm.hpp")
