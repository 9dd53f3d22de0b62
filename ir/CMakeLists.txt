# The specification IR: formulas, the six spec parts, the error type, Semantics.
# Front ends produce it and the engines consume it; it depends on nothing else.
file(GLOB GR1X_IR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gr1x_ir STATIC ${GR1X_IR_SOURCES})
add_library(gr1x::ir ALIAS gr1x_ir)
target_include_directories(gr1x_ir PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(gr1x_ir PROPERTIES POSITION_INDEPENDENT_CODE ON)
