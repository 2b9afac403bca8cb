# A research code fetching talus: FetchContent from a source archive given as a file:// URL
# (made from CMakeLists.txt, cmake/ and include/ only, so the package must be self-contained).
cmake_minimum_required(VERSION 3.25)
project(talus_consumer_fetch_content LANGUAGES CXX)

if(NOT TALUS_ARCHIVE)
  message(FATAL_ERROR "pass -DTALUS_ARCHIVE=<path to a talus source .tar.gz>")
endif()
include(FetchContent)
FetchContent_Declare(talus URL "file://${TALUS_ARCHIVE}" DOWNLOAD_EXTRACT_TIMESTAMP TRUE)
FetchContent_MakeAvailable(talus)

# As a dependency talus must not build its tests or examples (PROJECT_IS_TOP_LEVEL guards).
get_property(talus_subdirectories DIRECTORY ${talus_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
if(talus_subdirectories OR TARGET talus_headers)
  message(FATAL_ERROR "talus fetched as a dependency added its own tests or examples: ${talus_subdirectories}")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../programs.cmake)
