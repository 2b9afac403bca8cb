# Runs TOOL with ARGS ('|'-separated), in a fresh FRESH_DIR if given, and checks the exit code
# and stdout/stderr regexes.
string(REPLACE "|" ";" args "${ARGS}")
if(DEFINED FRESH_DIR)  # a case whose output a rerun would otherwise reuse
  file(REMOVE_RECURSE "${FRESH_DIR}")
endif()
execute_process(COMMAND ${TOOL} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT_RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED STDOUT_REGEX AND NOT out MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match '${STDOUT_REGEX}':\n${out}")
endif()
if(DEFINED STDERR_REGEX AND NOT err MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match '${STDERR_REGEX}':\n${err}")
endif()
