# The API reference of the public headers builds with no doxygen warning (docs/Doxyfile.in sets
# WARN_AS_ERROR = FAIL_ON_WARNINGS: a malformed command or a broken link fails the test).
set(test_name "docs: API reference (doxygen, warnings are errors)")
if(DOXYGEN_FOUND)
  add_test(NAME "${test_name}" COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/docs/Doxyfile)
else()
  add_test(NAME "${test_name}" COMMAND ${CMAKE_COMMAND} -E echo "doxygen is not installed (tools/install-deps installs it)")
  set_tests_properties("${test_name}" PROPERTIES WILL_FAIL TRUE)
endif()
