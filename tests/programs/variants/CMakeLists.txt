# CTest cases of the variants program (examples/variants): bad input is one line naming the flag
# with exit code 2, before any run; results do not depend on --threads.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()
set(tool $<TARGET_FILE:variants>)
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/../phase_diagram/tiny_bed.data)

# A library parameter of two words is named as the flag ("initial window" as --initial-window).
foreach(case IN ITEMS "--dt|-1;--dt" "--bed|/nonexistent/bed.data;--bed" "--particles|0;--particles"
                      "--initial-window|0;--initial-window" "--tangential-stiffness|-1;--tangential-stiffness"
                      "--threads|0;--threads")
  list(GET case 0 arguments)
  list(GET case 1 flag)
  add_test(NAME "variants cli: bad ${flag}" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=${arguments}"
           -DEXPECT_RC=2 "-DSTDERR_REGEX=^variants: ${flag}[^\n]*\n$" -P ${run_case})
endforeach()
add_test(NAME "variants cli: --version" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--version" -DEXPECT_RC=0
         "-DSTDOUT_REGEX=^variants \\(talus ${PROJECT_VERSION}\\)\n$" -P ${run_case})
add_test(NAME "variants cli: --help shows --threads and its default" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--help"
         -DEXPECT_RC=0 "-DSTDOUT_REGEX=--threads INT[^\n]*worker threads [^\n]*\\(default 1;" -P ${run_case})

add_test(NAME "variants cli: --dt too long for the contacts is refused before running"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--bed|${bed}|--amplitude|0.2|--frequency|10|--dt|3e-4"
          -DEXPECT_RC=2 "-DSTDERR_REGEX=^variants: --dt: 0.0003 s resolves the shortest contact [^\n]*--force runs it anyway.\n$"
          -P ${run_case})
add_test(NAME "variants cli: --implicit-dt too long is refused as --implicit-dt"
  COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} "-DARGS=--bed|${bed}|--amplitude|0.2|--frequency|10|--implicit-dt|1e-4"
          -DEXPECT_RC=2 "-DSTDERR_REGEX=^variants: --implicit-dt: 0.0001 s resolves the shortest contact[^\n]*\n$"
          -P ${run_case})

# File arguments variants cannot use: refused in one line before any run (no progress line first).
set(short_run "--bed|${bed}|--amplitude|0.2|--frequency|10|--duration|0.002")
add_test(NAME "variants cli: --out at a directory" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool}
         "-DARGS=${short_run}|--out|${CMAKE_CURRENT_BINARY_DIR}" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^variants: --out: '[^\n]*programs/variants' is a directory, not a file\n$" -P ${run_case})
add_test(NAME "variants cli: --out in a missing directory" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool}
         "-DARGS=${short_run}|--out|${CMAKE_CURRENT_BINARY_DIR}/no/such/table.csv" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^variants: --out: directory '[^\n]*programs/variants/no/such' does not exist\n$" -P ${run_case})
add_test(NAME "variants cli: --bed at a directory" COMMAND ${CMAKE_COMMAND} -DTOOL=${tool}
         "-DARGS=--bed|${CMAKE_CURRENT_SOURCE_DIR}" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^variants: --bed: '[^\n]*programs/variants' is a directory, not a file\n$" -P ${run_case})

# The five variants at --threads 1 and 2 on the tiny bed: the same table, bit for bit.
add_test(NAME "variants cli: --threads 2 gives the --threads 1 table"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/threads.sh ${tool} ${bed} ${CMAKE_CURRENT_BINARY_DIR}/threads)
set_tests_properties("variants cli: --threads 2 gives the --threads 1 table" PROPERTIES
  ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 120)
