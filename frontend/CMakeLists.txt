# Readers and writers of specification formats: slugsin, LTLMoP .spec/.regions, Structured English.
file(GLOB GR1X_FRONTEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gr1x_frontend STATIC ${GR1X_FRONTEND_SOURCES})
add_library(gr1x::frontend ALIAS gr1x_frontend)
target_include_directories(gr1x_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gr1x_frontend PUBLIC gr1x::ir PRIVATE nlohmann_json::nlohmann_json)
