# A research code vendoring talus's source tree: add_subdirectory.
cmake_minimum_required(VERSION 3.25)
project(talus_consumer_add_subdirectory LANGUAGES CXX)

if(NOT TALUS_SOURCE)
  message(FATAL_ERROR "pass -DTALUS_SOURCE=<talus source directory>")
endif()
add_subdirectory(${TALUS_SOURCE} talus)

# As a dependency talus must not build its tests or examples (PROJECT_IS_TOP_LEVEL guards).
get_property(talus_subdirectories DIRECTORY ${TALUS_SOURCE} PROPERTY SUBDIRECTORIES)
if(talus_subdirectories OR TARGET talus_headers)
  message(FATAL_ERROR "talus as a subproject added its own tests or examples: ${talus_subdirectories}")
endif()
if(TALUS_INSTALL)
  message(FATAL_ERROR "talus as a subproject enabled its install rules by default")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../programs.cmake)
