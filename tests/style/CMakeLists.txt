# The C++ sources keep the tree's format (.clang-format, clang-format 16) and its 120-column limit.
set(test_name "style: the C++ sources match .clang-format, lines at most 120 columns (tools/format --check)")
add_test(NAME "${test_name}" COMMAND ${PROJECT_SOURCE_DIR}/tools/format --check)
