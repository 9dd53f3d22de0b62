# Google Benchmark suite: enumeration, solve throughput, global vs local resynthesis.
file(GLOB GR1X_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(GR1X_BENCH_SOURCES)
  add_executable(gr1x_bench ${GR1X_BENCH_SOURCES})
  target_link_libraries(gr1x_bench PRIVATE gr1x::exec gr1x::frontend gr1x::solver benchmark::benchmark)
  set_target_properties(gr1x_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The benchmark family as slugsin files, for gr1x solve and other tools.
add_executable(gr1x_gridgen tools/gridgen.cpp grid_spec.cpp)
target_include_directories(gr1x_gridgen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gr1x_gridgen PRIVATE gr1x::frontend gr1x::solver)
set_target_properties(gr1x_gridgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(gr1x_mailbotgen tools/mailbotgen.cpp mailbot_spec.cpp)
target_include_directories(gr1x_mailbotgen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gr1x_mailbotgen PRIVATE gr1x::frontend gr1x::solver)
set_target_properties(gr1x_mailbotgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(GR1X_BUILD_TESTS)
  add_test(NAME Mailbotgen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_mailbotgen>' 8 12 > mailbotgen-8-12.slugsin && '$<TARGET_FILE:gr1x>' solve mailbotgen-8-12.slugsin --semantics robotics --stats; test $? -eq 10")
  # The file it writes solves through the CLI with the family's verdict.
  add_test(NAME Gridgen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_gridgen>' 25 3 --blocked > gridgen-25-3.slugsin && '$<TARGET_FILE:gr1x>' solve gridgen-25-3.slugsin --stats; test $? -eq 10")
endif()
