find_package(CLI11 REQUIRED)
find_package(OpenMP)
add_executable(variants main.cpp)
target_link_libraries(variants PRIVATE talus::intruder CLI11::CLI11)
if(OpenMP_CXX_FOUND)  # --threads
  target_link_libraries(variants PRIVATE OpenMP::OpenMP_CXX)
endif()
set_target_properties(variants PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
