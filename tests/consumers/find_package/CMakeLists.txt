# A research code using an installed talus: find_package against an install prefix.
cmake_minimum_required(VERSION 3.25)
project(talus_consumer_find_package LANGUAGES CXX)

find_package(talus 0.1 REQUIRED CONFIG)

# The headers must come from the install prefix, not from the source tree.
get_target_property(talus_includes talus::talus INTERFACE_INCLUDE_DIRECTORIES)
cmake_path(GET talus_DIR PARENT_PATH talus_share)  # <prefix>/share/cmake
cmake_path(GET talus_share PARENT_PATH talus_share)
cmake_path(GET talus_share PARENT_PATH talus_prefix)
if(NOT talus_includes STREQUAL "${talus_prefix}/include")
  message(FATAL_ERROR "talus::talus includes '${talus_includes}', expected '${talus_prefix}/include'")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../programs.cmake)
