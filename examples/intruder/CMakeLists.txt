# The paper's oscillating intruder (main.cpp); examples/drag is the same program dragging it.
talus_intruder_program(intruder main.cpp)
# The plotting scripts both programs call, in share/talus (build tree and install).
set(intruder_scripts ${PROJECT_SOURCE_DIR}/tools/plot_intruder.py ${PROJECT_SOURCE_DIR}/tools/talus_figures.py)
foreach(script IN LISTS intruder_scripts)
  get_filename_component(name ${script} NAME)
  configure_file(${script} ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/talus/${name} COPYONLY)
endforeach()
install(FILES ${intruder_scripts} DESTINATION ${CMAKE_INSTALL_DATADIR}/talus)
