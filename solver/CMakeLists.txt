# The game: specification IR, explicit game graph, engines and strategies.
file(GLOB GR1X_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The graphblas engine is a plugin (below), not part of the library.
list(REMOVE_ITEM GR1X_SOLVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/engine_graphblas.cpp)
add_library(gr1x_solver STATIC ${GR1X_SOLVER_SOURCES})
add_library(gr1x::solver ALIAS gr1x_solver)
target_include_directories(gr1x_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gr1x_solver PUBLIC gr1x::ir TBB::tbb Threads::Threads ${CMAKE_DL_LIBS})
# Engines register themselves from static initialisers: keep every object file.
set_target_properties(gr1x_solver PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Engine plugins (src/engine_plugin.hpp): gr1x_engine_graphblas.so holds the
# graphblas engine and is the only thing that links SuiteSparse:GraphBLAS
# (179 MB with libgomp, 4 ms of relocation in every process that maps it).
# The registry dlopens it on first use from the executable's directory, from
# GR1X_PLUGIN_INSTALL_RELDIR relative to it (the install layout), or from
# the build tree's top directory, where it is written next to gr1x.
include(GNUInstallDirs)
set(GR1X_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/gr1x)
file(RELATIVE_PATH GR1X_PLUGIN_INSTALL_RELDIR ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${GR1X_PLUGIN_INSTALL_DIR})
set_source_files_properties(src/engine_plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "GR1X_PLUGIN_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";GR1X_PLUGIN_INSTALL_RELDIR=\"${GR1X_PLUGIN_INSTALL_RELDIR}\"")
add_library(gr1x_engine_graphblas MODULE src/engine_graphblas.cpp)
# No gr1x library is linked in: the plugin's references to gr1x bind to the
# executable's copies, which every executable linking gr1x_solver exports
# (plugin_exports.list, below). Only the headers are needed here.
target_include_directories(gr1x_engine_graphblas PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src $<TARGET_PROPERTY:gr1x_ir,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(gr1x_engine_graphblas PRIVATE GraphBLAS::GraphBLAS)
set_target_properties(gr1x_engine_graphblas PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Whatever links the solver can ask for the graphblas engine: build the
# plugin with it.
add_dependencies(gr1x_solver gr1x_engine_graphblas)
target_link_options(gr1x_solver INTERFACE
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/plugin_exports.list>")
install(TARGETS gr1x_engine_graphblas LIBRARY DESTINATION ${GR1X_PLUGIN_INSTALL_DIR})
