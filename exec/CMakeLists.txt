# Executing strategies: stepping, the open-world loop, the simulator, and the gr1x CLI.
file(GLOB GR1X_EXEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gr1x_exec STATIC ${GR1X_EXEC_SOURCES})
add_library(gr1x::exec ALIAS gr1x_exec)
target_include_directories(gr1x_exec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The public headers name only solver and IR types. The front end is linked
# privately, for the sources that load missions (the executor's re-solving).
target_link_libraries(gr1x_exec PUBLIC gr1x::solver PRIVATE gr1x::frontend nlohmann_json::nlohmann_json)

file(GLOB GR1X_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(gr1x ${GR1X_CLI_SOURCES})
target_link_libraries(gr1x PRIVATE gr1x::exec gr1x::frontend gr1x::solver nlohmann_json::nlohmann_json)
set_target_properties(gr1x PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
