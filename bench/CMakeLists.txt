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
if(GR1X_BUILD_TESTS)
  # The file it writes solves through the CLI with the family's verdict.
  add_test(NAME Gridgen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_gridgen>' 25 3 --blocked > gridgen-25-3.slugsin && '$<TARGET_FILE:gr1x>' solve gridgen-25-3.slugsin --stats; test $? -eq 10")
endif()

# The evasion family as slugsin files.
add_executable(gr1x_evasiongen tools/evasiongen.cpp evasion_spec.cpp)
target_include_directories(gr1x_evasiongen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gr1x_evasiongen PRIVATE gr1x::frontend gr1x::solver)
set_target_properties(gr1x_evasiongen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(GR1X_BUILD_TESTS)
  # The smallest of the family (2^16 valuations) solves through the CLI with
  # the graphblas engine and the default one alike: the same verdict.
  add_test(NAME Evasiongen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_evasiongen>' 4 8 > evasion-4-8.slugsin && '$<TARGET_FILE:gr1x>' solve evasion-4-8.slugsin --stats; a=$?; '$<TARGET_FILE:gr1x>' solve evasion-4-8.slugsin --engine graphblas; b=$?; echo verdicts $a $b; test $a -eq $b && { test $a -eq 10 || test $a -eq 20; }")
endif()
