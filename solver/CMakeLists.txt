# The game: specification IR, explicit game graph, engines and strategies.
file(GLOB GR1X_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gr1x_solver STATIC ${GR1X_SOLVER_SOURCES})
add_library(gr1x::solver ALIAS gr1x_solver)
target_include_directories(gr1x_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gr1x_solver PUBLIC gr1x::ir TBB::tbb Threads::Threads PRIVATE GraphBLAS::GraphBLAS)
# Engines register themselves from static initialisers: keep every object file.
set_target_properties(gr1x_solver PROPERTIES POSITION_INDEPENDENT_CODE ON)
