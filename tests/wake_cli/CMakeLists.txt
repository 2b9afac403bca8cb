# CTest cases of the wake program (examples/wake): bad input is one line naming the flag with exit
# code 2; a short run on the phase_diagram fixture bed writes wake.csv and summary.json.
if(NOT TALUS_BUILD_EXAMPLES)
  return()
endif()
set(run_case ${CMAKE_CURRENT_SOURCE_DIR}/../phase_diagram_cli/run_case.cmake)
set(bed ${CMAKE_CURRENT_SOURCE_DIR}/../phase_diagram_cli/tiny_bed.data)
foreach(case IN ITEMS "--periods|0;--periods" "--resolution|-1;--resolution" "--frequency|0;--frequency"
                      "--samples-per-period|0.5;--samples-per-period" "--damping-time|-1;--damping-time")
  list(GET case 0 arguments)
  list(GET case 1 flag)
  add_test(NAME "wake cli: bad ${flag}" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=--bed|${bed}|${arguments}"
           -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: ${flag}[^\n]*\n$" -P ${run_case})
endforeach()
# The range and the value exactly ("." for the "]": brackets would stop CMake splitting the arguments).
add_test(NAME "wake cli: --periods above 1e4 names the range and the value" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
         "-DARGS=--bed|${bed}|--periods|20000" -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --periods: must lie in \\(0, 10000., got 20000\n$"
         -P ${run_case})
# The time-step check of intruder and phase_diagram (a dt too long for the shortest contact was run,
# giving a wrong rise rate with exit 0): refused before any work, --force runs it warned.
add_test(NAME "wake cli: --dt too long for the contacts is refused before running"
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake>
          "-DARGS=--bed|${bed}|--amplitude|0.1|--frequency|20|--periods|1|--dt|5e-5|--out|${CMAKE_CURRENT_BINARY_DIR}/refused-dt"
          -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --dt: 5e-05 s resolves the shortest contact [^\n]*recommended dt <= [^\n]*--force runs it anyway.\n$"
          -P ${run_case})
add_test(NAME "wake cli: unreadable --bed" COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:wake> "-DARGS=--bed|/nonexistent.data"
         -DEXPECT_RC=2 "-DSTDERR_REGEX=^wake: --bed: cannot read[^\n]*\n$" -P ${run_case})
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
