# talus_intruder_program(NAME SOURCE): a program over examples/intruder/intruder_app.hpp (intruder,
# drag): each main names its simulation type. It finds its plotting script relative to itself
# (override with INTRUDER_PLOT_SCRIPT): bin/../share/talus, in the build tree as installed
# (examples/intruder/CMakeLists.txt puts the scripts there).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP)
function(talus_intruder_program name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE talus::intruder CLI11::CLI11 nlohmann_json::nlohmann_json)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  file(RELATIVE_PATH script_dir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/talus)
  target_compile_definitions(${name} PRIVATE INTRUDER_SCRIPT_DIR="${script_dir}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# Every examples/<name>/CMakeLists.txt is one example program.
file(GLOB talus_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(example IN LISTS talus_examples)
  get_filename_component(dir ${example} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

# `cmake --install` puts the programs in bin/ (intruder and drag: talus_intruder_program above,
# their plotting scripts in share/talus/ beside them).
foreach(program IN ITEMS phase_diagram wake variants restitution bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
