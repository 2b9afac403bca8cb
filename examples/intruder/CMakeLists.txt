find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP)
# One program (intruder_app.hpp) for two motions: each main names its simulation type. intruder is
# the paper's oscillation (main.cpp here); drag drags the intruder one way (examples/drag/main.cpp).
foreach(program IN ITEMS intruder drag)
  if(program STREQUAL "intruder")
    add_executable(${program} main.cpp)
  else()
    add_executable(${program} ${PROJECT_SOURCE_DIR}/examples/drag/main.cpp)
  endif()
  target_link_libraries(${program} PRIVATE talus::talus CLI11::CLI11 nlohmann_json::nlohmann_json)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${program} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  # The plotting script the program calls (override at run time with INTRUDER_PLOT_SCRIPT).
  target_compile_definitions(${program} PRIVATE INTRUDER_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_intruder.py")
  set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
