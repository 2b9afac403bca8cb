# The numbered tutorials: each a short program a research code can copy, each run by the tests
# (it checks its own result and exits non-zero when the check fails).
file(GLOB talus_tutorials CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source IN LISTS talus_tutorials)
  get_filename_component(name ${source} NAME_WE)
  add_executable(tutorial_${name} ${source})
  target_link_libraries(tutorial_${name} PRIVATE talus::talus)
  set_target_properties(tutorial_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tutorials)
  if(TALUS_BUILD_TESTS)
    add_test(NAME "tutorial: ${name}" COMMAND tutorial_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
