# The one harness of the programs' command-line cases: runs TOOL once and checks its exit status
# and output.
#   cmake -DTOOL=<path> -DARGS="<args separated by |>" -DEXPECT_RC=<n>
#         [-DSTDOUT_REGEX=<regex>] [-DSTDERR_REGEX=<regex>] [-DSTDERR_ABSENT_REGEX=<regex>]
#         [-DFRESH_DIR=<dir>] [-DABSENT_PATH=<path>] [-DONE_ERROR_LINE=ON] -P programs/cli_case.cmake
# FRESH_DIR is removed before the run (a case whose output a rerun would otherwise reuse);
# ABSENT_PATH is removed before the run and must not exist after it.
string(REPLACE "|" ";" arguments "${ARGS}")
foreach(path IN ITEMS "${FRESH_DIR}" "${ABSENT_PATH}")
  if(NOT path STREQUAL "")
    file(REMOVE_RECURSE "${path}")
  endif()
endforeach()
execute_process(COMMAND ${TOOL} ${arguments} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
get_filename_component(program "${TOOL}" NAME)
set(report "${program} ${arguments}\n  exit status ${rc}\n  stdout: ${out}\n  stderr: ${err}")
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit status ${EXPECT_RC}\n${report}")
endif()
if(DEFINED STDOUT_REGEX AND NOT out MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match '${STDOUT_REGEX}'\n${report}")
endif()
if(DEFINED STDERR_REGEX AND NOT err MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}'\n${report}")
endif()
if(DEFINED STDERR_ABSENT_REGEX AND err MATCHES "${STDERR_ABSENT_REGEX}")
  message(FATAL_ERROR "stderr matches '${STDERR_ABSENT_REGEX}', which it must not\n${report}")
endif()
if(DEFINED ABSENT_PATH AND NOT ABSENT_PATH STREQUAL "" AND EXISTS "${ABSENT_PATH}")
  message(FATAL_ERROR "'${ABSENT_PATH}' exists after the run, which must not write it\n${report}")
endif()
if(ONE_ERROR_LINE)
  # Exactly one non-empty line on stderr, nothing on stdout.
  string(REGEX REPLACE "\n$" "" trimmed "${err}")
  if(trimmed STREQUAL "" OR trimmed MATCHES "\n" OR NOT out STREQUAL "")
    message(FATAL_ERROR "expected one error line and no output\n${report}")
  endif()
endif()
