# Driver of one compile_fail test. CTest cannot express "must fail AND the diagnostic must say X"
# with properties alone (PASS_REGULAR_EXPRESSION ignores the exit code, WILL_FAIL inverts the
# result of whatever decided it), so this script compiles the file once and checks both.
#
#   -DCOMPILER=<c++> -DFLAGS_FILE=<response file> -DSOURCE=<file.cpp>
#   -DEXPECT=<regex>@@<regex>...   every regex must match the diagnostics (failing files only)
#   -DSHOULD_COMPILE=ON            the control file: must compile, diagnostics are printed
foreach(variable IN ITEMS COMPILER FLAGS_FILE SOURCE)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "run_compile_fail.cmake: -D${variable}=... is required")
  endif()
endforeach()

execute_process(
  COMMAND "${COMPILER}" "@${FLAGS_FILE}" "${SOURCE}"
  RESULT_VARIABLE result
  OUTPUT_VARIABLE output
  ERROR_VARIABLE output)
# Plain quotes whatever the locale, so the expectations need not match typographic ones.
string(REGEX REPLACE "‘|’" "'" output "${output}")

if(SHOULD_COMPILE)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${SOURCE} must compile but did not:\n${output}")
  endif()
  message(STATUS "${SOURCE} compiles")
  return()
endif()

if(result EQUAL 0)
  message(FATAL_ERROR "${SOURCE} compiled but must be rejected")
endif()
string(REPLACE "@@" ";" expectations "${EXPECT}")
foreach(expectation IN LISTS expectations)
  if(NOT output MATCHES "${expectation}")
    message(FATAL_ERROR "${SOURCE} was rejected, but the diagnostic does not match '${expectation}':\n${output}")
  endif()
endforeach()
message(STATUS "${SOURCE} rejected as expected")
