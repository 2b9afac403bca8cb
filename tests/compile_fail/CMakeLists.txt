# Must-not-compile tests. Each case is an EXCLUDE_FROM_ALL target; its CTest test builds it and
# passes only if the build fails, the compiler names the concept that is not met
# ("required for the satisfaction of 'concept<Parameter>'", any quote characters) AND the
# diagnostic is short: at most talus_max_error_lines lines containing "error:" (every case gives
# 4 with g++ 12; an unconstrained parameter gave 18). One control case must compile, one unrelated
# compile error must not be taken for a concept failure, and one long diagnostic must be rejected.

set(talus_max_error_lines 6)

function(talus_compile_case name expect pattern)
  add_executable(${name} EXCLUDE_FROM_ALL ${name}.cpp)
  target_link_libraries(${name} PRIVATE talus_headers)
  set(test_name "compile_fail: ${name}")
  add_test(NAME "${test_name}"
           COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${CMAKE_BINARY_DIR} -DTARGET=${name} -DEXPECT=${expect}
                   -DMAX_ERROR_LINES=${talus_max_error_lines} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_build.cmake)
  # Builds in one tree must not run concurrently.
  set_tests_properties("${test_name}" PROPERTIES PASS_REGULAR_EXPRESSION "${pattern}"
                       FAIL_REGULAR_EXPRESSION "UNEXPECTED BUILD RESULT|DIAGNOSTIC TOO LONG"
                       RESOURCE_LOCK talus_compile_fail_tree)
endfunction()

# The diagnostic g++ gives for an unmet constraint, naming the concept and the parameter.
function(talus_unmet concept parameter out)
  set(${out} "satisfaction of [^A-Za-z_]*${concept}<${parameter}>" PARENT_SCOPE)
endfunction()

talus_unmet(space_type Space space_pattern)
talus_unmet(contact_model Contact contact_pattern)
talus_unmet(integrator Integrator integrator_pattern)
talus_unmet(boundary Boundary boundary_pattern)
talus_unmet(driver Driver driver_pattern)
talus_unmet(neighbor_search Neighbor neighbor_pattern)
talus_unmet(intruder_system Simulation intruder_pattern)
talus_unmet(integrator_for "Integrator, Contact" integrator_for_pattern)
talus_unmet(checkpointable_simulation Sim checkpointable_pattern)

talus_compile_case(bad_space fail "${space_pattern}")
talus_compile_case(bad_contact fail "${contact_pattern}")
talus_compile_case(bad_contact_no_cache fail "${contact_pattern}")
talus_compile_case(bad_contact_no_history_flag fail "${contact_pattern}")
talus_compile_case(bad_integrator fail "${integrator_pattern}")
talus_compile_case(bad_friction_law fail "${integrator_for_pattern}")
talus_compile_case(bad_boundary fail "${boundary_pattern}")
talus_compile_case(bad_driver fail "${driver_pattern}")
talus_compile_case(bad_neighbor fail "${neighbor_pattern}")
talus_compile_case(bad_motion fail "${intruder_pattern}")
talus_compile_case(bad_checkpoint fail "${checkpointable_pattern}")
# A static_assert of the runner, not a constraint: it names what the observer lacks.
talus_compile_case(bad_observer fail "talus::run observer: needs `talus::run::schedule when[(][)] const`")
talus_compile_case(control_valid pass "build of control_valid: passed as expected")
talus_compile_case(harness_unrelated_error fail "${contact_pattern}")
set_tests_properties("compile_fail: harness_unrelated_error" PROPERTIES WILL_FAIL TRUE)
talus_compile_case(harness_long_diagnostic fail "DIAGNOSTIC TOO LONG: harness_long_diagnostic gave [0-9]+ lines")
set_tests_properties("compile_fail: harness_long_diagnostic" PROPERTIES FAIL_REGULAR_EXPRESSION "UNEXPECTED BUILD RESULT")
