find_package(doctest 2.4 REQUIRED)
find_package(OpenMP)
include(doctest)

# talus_add_test(NAME SOURCE [COMPILE-OPTION...]): one doctest executable registered with CTest.
function(talus_add_test name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE talus_headers doctest::doctest)
  target_compile_options(${name} PRIVATE ${ARGN})
  if(OpenMP_CXX_FOUND)
    # Threaded code paths are tested (and must give the serial bits).
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  target_compile_definitions(${name} PRIVATE DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
    TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TALUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Parsing talus, Eigen, Boost and doctest is half of each test's compile time: one precompiled
  # header for every test built with the same options.
  get_property(pch_owner GLOBAL PROPERTY talus_test_pch_owner)
  if(ARGN OR NOT pch_owner)
    target_precompile_headers(${name} PRIVATE talus_include.hpp <doctest/doctest.h>)
    if(NOT ARGN)
      set_property(GLOBAL PROPERTY talus_test_pch_owner ${name})
    endif()
  else()
    target_precompile_headers(${name} REUSE_FROM ${pch_owner})
  endif()
  # Passive OpenMP waits: spinning threads starve each other on a loaded 2-core CI machine.
  doctest_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

# Every tests/test_*.cpp is one doctest executable.
file(GLOB talus_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source IN LISTS talus_test_sources)
  get_filename_component(name ${source} NAME_WE)
  talus_add_test(${name} ${source})
endforeach()

# The four-lane AVX kernel (compiled where __AVX__ is on) must give the bits of the generic
# kernel, as the portable two-lane one does: the kernel tests again, built for AVX2 with FMA
# (no contraction, as TALUS_NATIVE builds), where this compiler and CPU can run that code.
if(NOT TALUS_NATIVE AND NOT TALUS_SANITIZE)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma -ffp-contract=off")
  check_cxx_source_runs([[
    #include <immintrin.h>
    int main() { volatile double x = 2.0; __m256d a = _mm256_sqrt_pd(_mm256_set1_pd(x));
                 return _mm256_cvtsd_f64(a) > 1.4 ? 0 : 1; }]] TALUS_CAN_RUN_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  if(TALUS_CAN_RUN_AVX2)
    talus_add_test(test_fast_paths_avx2 test_fast_paths.cpp -mavx2 -mfma -ffp-contract=off)
    talus_add_test(test_kernel_avx2 test_kernel.cpp -mavx2 -mfma -ffp-contract=off)
  else()
    message(STATUS "talus: this machine cannot run AVX2 code; the four-lane kernel's tests are not built")
  endif()
endif()

# Further test groups (must-not-compile, CLI, consumers) live in tests/<group>/CMakeLists.txt.
file(GLOB talus_test_groups CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(group IN LISTS talus_test_groups)
  get_filename_component(dir ${group} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
