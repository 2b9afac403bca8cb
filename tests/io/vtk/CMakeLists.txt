# VTK output read by VTK itself (the library ParaView is built on): a small program writes frames
# with known values, then /usr/bin/python3 reads them with vtkXMLPolyDataReader (Debian package
# python3-vtk9). Without that module the reader test reports itself skipped (exit code 77), except
# where CI=true (CI installs it, tools/install-deps): there it fails, as does a missing python3.

add_executable(io_vtk_sample write_sample.cpp)
target_link_libraries(io_vtk_sample PRIVATE talus_headers)

set(sample_dir ${CMAKE_CURRENT_BINARY_DIR}/sample)
add_test(NAME "io: write VTK sample frames" COMMAND io_vtk_sample ${sample_dir})
set_tests_properties("io: write VTK sample frames" PROPERTIES FIXTURES_SETUP io_vtk_sample)

if(EXISTS /usr/bin/python3 OR "$ENV{CI}" STREQUAL "true")
  add_test(NAME "io: VTK's vtkXMLPolyDataReader reads our frames (python3-vtk9)"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/read_with_vtk.py ${sample_dir})
  set_tests_properties("io: VTK's vtkXMLPolyDataReader reads our frames (python3-vtk9)" PROPERTIES
    FIXTURES_REQUIRED io_vtk_sample SKIP_RETURN_CODE 77)
else()
  message(WARNING "/usr/bin/python3 not found: the VTK reader test of talus::io is not registered")
endif()
