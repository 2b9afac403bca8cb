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

add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../consumer.cpp)
target_link_libraries(consumer PRIVATE talus::talus)
enable_testing()
add_test(NAME consumer COMMAND consumer)
# The paper's module, its own target over the framework.
add_executable(intruder_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../intruder_consumer.cpp)
target_link_libraries(intruder_consumer PRIVATE talus::intruder)
add_test(NAME intruder_consumer COMMAND intruder_consumer)
