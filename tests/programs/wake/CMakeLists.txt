# CTest cases of the wake program (examples/wake): bad input is one line naming the flag with exit
# code 2; a short run on the phase_diagram fixture bed writes wake.csv and summary.json.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../cli_case.cmake)
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/../phase_diagram/tiny_bed.data)
foreach(case IN ITEMS "--duration|0;--duration" "--resolution|-1;--resolution" "--frequency|0;--frequency"
                      "--samples-per-period|0.5;--samples-per-period" "--damping-time|-1;--damping-time")
  list(GET case 0 arguments)
  list(GET case 1 flag)
  add_test(NAME "wake cli: bad ${flag}" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=--bed|${bed}|${arguments}"
           -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: ${flag}[^\n]*\n$" -P ${run_case})
endforeach()
# The range and the value exactly ("." for the "]": brackets would stop CMake splitting the arguments).
add_test(NAME "wake cli: --duration above 1e4 periods names the limit and the value" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
         "-DARGS=--bed|${bed}|--frequency|20|--duration|1000" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^wake: --duration: 1000 s is 20000 drive periods, more than 10000\n$" -P ${run_case})
# The time-step check of intruder and phase_diagram (a dt too long for the shortest contact was run,
# giving a wrong rise rate with exit 0): refused before any work, --force runs it warned.
add_test(NAME "wake cli: --dt too long for the contacts is refused before running"
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
          "-DARGS=--bed|${bed}|--amplitude|0.1|--frequency|20|--duration|0.05|--dt|5e-5|--out|${CMAKE_CURRENT_BINARY_DIR}/refused-dt"
          -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --dt: 5e-05 s resolves the shortest contact [^\n]*recommended dt <= [^\n]*--force runs it anyway.\n$"
          -P ${run_case})
add_test(NAME "wake cli: unreadable --bed" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=--bed|/nonexistent.data"
         -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --bed: cannot read[^\n]*\n$" -P ${run_case})
add_test(NAME "wake cli: --version" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=--version" -DEXPECT_RC=0
         "-DSTDOUT_REGEX=^wake \\(talus ${PROJECT_VERSION}\\)\n$" -P ${run_case})
# File arguments wake cannot use: refused in one line before any work (no progress line first).
set(short_run "--bed|${bed}|--amplitude|0.1|--frequency|20|--duration|0.005")
set(a_file ${CMAKE_CURRENT_BINARY_DIR}/CTestTestfile.cmake)  # a regular file that exists when the tests run
add_test(NAME "wake cli: --out at a file" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=${short_run}|--out|${a_file}"
         -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --out: '[^\n]*CTestTestfile.cmake' is a file, not a directory\n$" -P ${run_case})
add_test(NAME "wake cli: --out under a file" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=${short_run}|--out|${a_file}/run"
         -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --out: cannot create directory '[^\n]*CTestTestfile.cmake/run': Not a directory\n$" -P ${run_case})
add_test(NAME "wake cli: --bed at a directory" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
         "-DARGS=--bed|${CMAKE_CURRENT_SOURCE_DIR}|--out|${CMAKE_CURRENT_BINARY_DIR}/bed-dir" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^wake: --bed: '[^\n]*programs/wake' is a directory, not a file\n$" -P ${run_case})
foreach(case IN ITEMS locked read-only)
  add_test(NAME "wake cli: a ${case} --out is refused before any work"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_refusals.sh ${case} $<TARGET_FILE:wake> ${bed} ${CMAKE_CURRENT_BINARY_DIR}/${case})
  set_tests_properties("wake cli: a ${case} --out is refused before any work" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
endforeach()
# A grid spacing whose cell count overflows (it used to hang): refused in double arithmetic.
add_test(NAME "wake cli: --resolution too fine for the wake region" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
         "-DARGS=${short_run}|--resolution|1e-300|--out|${CMAKE_CURRENT_BINARY_DIR}/fine" -DEXPECT_RC=2
         "-DSTDERR_REGEX=^wake: --resolution: 1e-300 m is too fine: the wake region [^\n]* would have more than 5e\\+07 cells\n$"
         -P ${run_case})
set_tests_properties("wake cli: --resolution too fine for the wake region" PROPERTIES TIMEOUT 30)
add_test(NAME "wake cli: a short run writes wake.csv and summary.json"
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> -DBED=${bed} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/run
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_short.cmake)

# tools/wake_table.py and tools/plot_wake.py with Debian's Python (plot_wake needs matplotlib).
set(debian_python /usr/bin/python3)
execute_process(COMMAND ${debian_python} -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(no_matplotlib EQUAL 0)
  add_test(NAME "wake cli: wake_table.py gives a hand-made run's cavity figures and refuses bad input; plot_wake.py draws"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wake_table.sh $<TARGET_FILE:wake> ${bed} ${CMAKE_CURRENT_BINARY_DIR}/table
            ${debian_python} ${PROJECT_SOURCE_DIR}/tools ${CMAKE_CURRENT_SOURCE_DIR}/fixture_run)
else()
  message(STATUS "talus: ${debian_python} cannot import matplotlib: the wake-table test is left out")
endif()
