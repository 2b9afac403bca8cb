# Every examples/<name>/CMakeLists.txt is one example program.
file(GLOB talus_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(example IN LISTS talus_examples)
  get_filename_component(dir ${example} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

# `cmake --install` puts the programs in bin/ (intruder and drag install their plotting scripts
# in share/talus/ beside them: examples/intruder/CMakeLists.txt).
foreach(program IN ITEMS phase_diagram wake variants restitution bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
