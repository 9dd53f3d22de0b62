# Google Benchmark suite: enumeration, solve throughput, global vs local resynthesis.
file(GLOB GR1X_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(GR1X_BENCH_SOURCES)
  add_executable(gr1x_bench ${GR1X_BENCH_SOURCES})
  target_link_libraries(gr1x_bench PRIVATE gr1x::exec gr1x::frontend gr1x::solver benchmark::benchmark)
  set_target_properties(gr1x_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
