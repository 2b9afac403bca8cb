# Builds one target of the test build tree and checks the result.
#   -DBINARY_DIR=<build tree> -DTARGET=<target> -DEXPECT=fail|pass [-DMAX_ERROR_LINES=<n>]
# Prints the compiler output (the CTest test matches the unmet concept's diagnostic in it) and
# fails with "UNEXPECTED BUILD RESULT" when the build did the opposite of EXPECT. A failing build
# must also be short: more than MAX_ERROR_LINES lines containing "error:" fail the case with
# "DIAGNOSTIC TOO LONG" and the count.
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BINARY_DIR}" --target "${TARGET}"
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
message("${output}")
if(EXPECT STREQUAL "fail" AND result EQUAL 0)
  message(FATAL_ERROR "UNEXPECTED BUILD RESULT: ${TARGET} compiled, but it must not")
elseif(EXPECT STREQUAL "pass" AND NOT result EQUAL 0)
  message(FATAL_ERROR "UNEXPECTED BUILD RESULT: ${TARGET} did not compile, but it must")
endif()
if(EXPECT STREQUAL "fail" AND DEFINED MAX_ERROR_LINES)
  # ';' would split the matches (CMake lists): replace it first. Each match is one whole line.
  string(REPLACE ";" "," flat "${output}")
  string(REGEX MATCHALL "[^\n]*error:[^\n]*" error_lines "${flat}")
  list(LENGTH error_lines error_count)
  message("error lines: ${error_count} (at most ${MAX_ERROR_LINES})")
  if(error_count GREATER MAX_ERROR_LINES)
    message(FATAL_ERROR "DIAGNOSTIC TOO LONG: ${TARGET} gave ${error_count} lines containing 'error:', "
                        "more than ${MAX_ERROR_LINES}")
  endif()
endif()
message("build of ${TARGET}: ${EXPECT}ed as expected")
