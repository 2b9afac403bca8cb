# The programs every consumer project builds and runs, against the targets it found: the framework
# (talus::talus) and the paper's module (talus::intruder).
add_executable(consumer ${CMAKE_CURRENT_LIST_DIR}/consumer.cpp)
target_link_libraries(consumer PRIVATE talus::talus)
add_executable(intruder_consumer ${CMAKE_CURRENT_LIST_DIR}/intruder_consumer.cpp)
target_link_libraries(intruder_consumer PRIVATE talus::intruder)
enable_testing()
add_test(NAME consumer COMMAND consumer)
add_test(NAME intruder_consumer COMMAND intruder_consumer)
