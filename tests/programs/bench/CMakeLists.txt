# CTest cases of the bench program (examples/bench): --version, the defaults in --help, a --bed
# that is a directory.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()
set(tool $<TARGET_FILE:bench>)
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/../phase_diagram/tiny_bed.data)

add_test(NAME "bench cli: --version" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--version" -DEXPECT_RC=0
         "-DSTDOUT_REGEX=^bench \\(talus ${PROJECT_VERSION}\\)\n$" -P ${run_case})
add_test(NAME "bench cli: --help shows every default" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--help" -DEXPECT_RC=0
         "-DSTDOUT_REGEX=^[^\n]*\nUsage: bench .*--replicate INT:INT in [^\n]*=1\n.*--fraction FLOAT:FLOAT in [^\n]*=1\n"
         -P ${run_case})
add_test(NAME "bench cli: --bed at a directory" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--bed|${CMAKE_CURRENT_SOURCE_DIR}"
         -DEXPECT_RC=2 "-DSTDERR_REGEX=^bench: --bed: [^\n]*directory[^\n]*\n$" -P ${run_case})
