# Executing strategies: stepping, the open-world loop, the simulator, and the gr1x CLI.
file(GLOB GR1X_EXEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gr1x_exec STATIC ${GR1X_EXEC_SOURCES})
add_library(gr1x::exec ALIAS gr1x_exec)
target_include_directories(gr1x_exec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The executor's public header names the front end's Mission and group
# contents (a robot program hands it a mission and grows its groups).
target_link_libraries(gr1x_exec PUBLIC gr1x::solver gr1x::frontend PRIVATE nlohmann_json::nlohmann_json)

file(GLOB GR1X_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(gr1x ${GR1X_CLI_SOURCES})
target_link_libraries(gr1x PRIVATE gr1x::exec gr1x::frontend gr1x::solver nlohmann_json::nlohmann_json)
set_target_properties(gr1x PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Example programs; their tests need testing on here, as exec/ is configured
# before the top level's enable_testing().
if(GR1X_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(examples)
# `cmake --install`: gr1x in bin/, its engine plugins in lib/gr1x/ (solver/CMakeLists.txt).
include(GNUInstallDirs)
install(TARGETS gr1x RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
