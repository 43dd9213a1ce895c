# API reference with Doxygen (Debian's doxygen; MathJax from libjs-mathjax). Target cdbcm_docs
# writes <build>/doxygen/html; the test docs/api_reference_warning_free runs the same and fails
# on any Doxygen warning (an undocumented public entity, a broken reference), so a new header
# cannot land without its documentation.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "cdbcm: doxygen not found, no API reference target (Debian package doxygen)")
  return()
endif()

set(CDBCM_DOXYGEN_OUTPUT "${PROJECT_BINARY_DIR}/doxygen")
set(CDBCM_MATHJAX_RELPATH "file:///usr/share/javascript/mathjax")
if(NOT EXISTS /usr/share/javascript/mathjax/MathJax.js)
  message(STATUS "cdbcm: libjs-mathjax not installed, the API reference will show equations as TeX")
endif()
configure_file("${PROJECT_SOURCE_DIR}/docs/Doxyfile.in" "${PROJECT_BINARY_DIR}/Doxyfile" @ONLY)

add_custom_target(cdbcm_docs
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${CDBCM_DOXYGEN_OUTPUT}"
  COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile"
  WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
  COMMENT "API reference in ${CDBCM_DOXYGEN_OUTPUT}/html/index.html"
  VERBATIM)

if(CDBCM_BUILD_TESTS AND NOT CDBCM_SANITIZE)
  add_test(NAME docs/api_reference_warning_free
           COMMAND "${CMAKE_COMMAND}" -E env "${DOXYGEN_EXECUTABLE}" "${PROJECT_BINARY_DIR}/Doxyfile"
           WORKING_DIRECTORY "${PROJECT_BINARY_DIR}")
  set_tests_properties(docs/api_reference_warning_free PROPERTIES LABELS docs)
endif()
