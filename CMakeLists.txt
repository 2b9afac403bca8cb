cmake_minimum_required(VERSION 3.25)
# The version is the library's own (include/talus/version.hpp), so the header and the package agree.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/talus/version.hpp talus_version_lines REGEX "^#define TALUS_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part IN ITEMS MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define TALUS_VERSION_${part} ([0-9]+).*" "\\1" talus_version_${part} "${talus_version_lines}")
endforeach()
project(talus VERSION ${talus_version_MAJOR}.${talus_version_MINOR}.${talus_version_PATCH} DESCRIPTION "Header-only C++20 DEM framework for granular media" LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)  # before the target: its install interface uses CMAKE_INSTALL_INCLUDEDIR
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(talus INTERFACE)
add_library(talus::talus ALIAS talus)
target_include_directories(talus INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(talus INTERFACE Eigen3::Eigen Boost::headers)
target_compile_features(talus INTERFACE cxx_std_20)

# The paper's experiment (include/talus/intruder/, <talus/intruder.hpp>), a module over the
# framework: the same include tree, a target of its own so a code says which part it uses.
add_library(talus_intruder INTERFACE)
add_library(talus::intruder ALIAS talus_intruder)
set_target_properties(talus_intruder PROPERTIES EXPORT_NAME intruder)
target_link_libraries(talus_intruder INTERFACE talus::talus)

option(TALUS_INSTALL "Generate install rules for talus (headers + CMake package)" ${PROJECT_IS_TOP_LEVEL})
if(TALUS_INSTALL)
  include(cmake/install.cmake)
endif()

if(PROJECT_IS_TOP_LEVEL)
  option(TALUS_BUILD_TESTS "Build the doctest suite" ON)
  option(TALUS_BUILD_EXAMPLES "Build the example programs" ON)
  # Native by default: the programs are built where they run, and it gives the same bits (no FMA
  # contraction). OFF for binaries that must run on other CPUs.
  option(TALUS_NATIVE "Compile examples, benchmarks and tests with -march=native (bits unchanged: no FMA contraction)" ON)
  option(TALUS_SINGLE_HEADER "Compile the test suite against single_include/ only" OFF)
  set(TALUS_SINGLE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/single_include CACHE PATH
    "Directory with the amalgamated talus/talus.hpp used by TALUS_SINGLE_HEADER")
  option(TALUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  add_compile_options(-Wall -Wextra)
  if(TALUS_NATIVE)
    # -ffp-contract=off: fused multiply-adds would round differently from the portable build.
    add_compile_options(-march=native -ffp-contract=off)
  endif()
  if(TALUS_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
  endif()

  # talus_headers: the target tests compile against (the tree, or the amalgamation).
  add_library(talus_headers INTERFACE)
  if(TALUS_SINGLE_HEADER)
    target_include_directories(talus_headers INTERFACE ${TALUS_SINGLE_INCLUDE_DIR})
    target_link_libraries(talus_headers INTERFACE Eigen3::Eigen Boost::headers)
    target_compile_definitions(talus_headers INTERFACE TALUS_SINGLE_HEADER=1)
    target_compile_features(talus_headers INTERFACE cxx_std_20)
  else()
    target_link_libraries(talus_headers INTERFACE talus::talus)
  endif()

  # The API reference: `cmake --build build --target docs` (doxygen; the tests build it too).
  configure_file(docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  find_package(Doxygen QUIET)
  if(DOXYGEN_FOUND)
    add_custom_target(docs COMMAND Doxygen::doxygen ${PROJECT_BINARY_DIR}/docs/Doxyfile
                      COMMENT "API reference: ${PROJECT_BINARY_DIR}/docs/api/html/index.html" VERBATIM)
  endif()

  if(TALUS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(TALUS_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
endif()
