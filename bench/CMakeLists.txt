# Benchmark support: the instance families (grid delivery, the mailbot in
# LTLMoP's encoding, evasion, generated buildings, growth sequences), shared
# by the benchmarks and the tools.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(gr1x_bench_families STATIC grid_spec.cpp mailbot_spec.cpp evasion_spec.cpp building_map.cpp growth.cpp)
target_include_directories(gr1x_bench_families PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gr1x_bench_families PUBLIC gr1x::frontend gr1x::solver)

# Google Benchmark suite: enumeration, solve throughput, the executor.
file(GLOB GR1X_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(GR1X_BUILD_BENCH AND GR1X_BENCH_SOURCES)
  find_package(benchmark REQUIRED)
  add_executable(gr1x_bench ${GR1X_BENCH_SOURCES})
  target_link_libraries(gr1x_bench PRIVATE gr1x_bench_families gr1x::exec gr1x::frontend gr1x::solver benchmark::benchmark)
  # Absolute, so that the suite finds data/ from any directory (__FILE__ is
  # relative under ccache's base_dir).
  target_compile_definitions(gr1x_bench PRIVATE GR1X_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  set_target_properties(gr1x_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# Global vs local re-solving on growing missions: a per-step CSV and the
# growth exponents (Eigen least squares), see tools/resolve_bench.cpp.
add_executable(gr1x_resolve_bench tools/resolve_bench.cpp)
target_link_libraries(gr1x_resolve_bench PRIVATE gr1x_bench_families gr1x::exec Eigen3::Eigen)
set_target_properties(gr1x_resolve_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Generated buildings as LTLMoP .regions (and the mailbot .spec on them).
add_executable(gr1x_mapgen tools/mapgen.cpp)
target_link_libraries(gr1x_mapgen PRIVATE gr1x_bench_families)
set_target_properties(gr1x_mapgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The benchmark family as slugsin files, for gr1x solve and other tools.
add_executable(gr1x_gridgen tools/gridgen.cpp)
target_link_libraries(gr1x_gridgen PRIVATE gr1x_bench_families)
set_target_properties(gr1x_gridgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(gr1x_mailbotgen tools/mailbotgen.cpp)
target_link_libraries(gr1x_mailbotgen PRIVATE gr1x_bench_families)
set_target_properties(gr1x_mailbotgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(GR1X_BUILD_TESTS)
  add_test(NAME Mailbotgen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_mailbotgen>' 8 12 > mailbotgen-8-12.slugsin && '$<TARGET_FILE:gr1x>' solve mailbotgen-8-12.slugsin --semantics robotics --stats; test $? -eq 10")
  # The file it writes solves through the CLI with the family's verdict.
  add_test(NAME Gridgen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_gridgen>' 25 3 --blocked > gridgen-25-3.slugsin && '$<TARGET_FILE:gr1x>' solve gridgen-25-3.slugsin --stats; test $? -eq 10")
  # A generated building and its mailbot mission solve through the CLI (realizable).
  add_test(NAME Mapgen.WritesAMailbotThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_mapgen>' 40 --seed 3 -o mapgen-40.regions --spec mapgen-40.spec && '$<TARGET_FILE:gr1x>' solve mapgen-40.spec; test $? -eq 10")
endif()

# One line per spec: the game's counts and a hash of all its arrays, to
# check that a speed-up builds the same game (tools/game_hash.cpp).
add_executable(gr1x_game_hash tools/game_hash.cpp)
target_link_libraries(gr1x_game_hash PRIVATE gr1x::exec gr1x::frontend gr1x::solver)
target_compile_definitions(gr1x_game_hash PRIVATE GR1X_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(gr1x_game_hash PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The evasion family as slugsin files.
add_executable(gr1x_evasiongen tools/evasiongen.cpp)
target_link_libraries(gr1x_evasiongen PRIVATE gr1x_bench_families)
set_target_properties(gr1x_evasiongen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(GR1X_BUILD_TESTS)
  # The smallest of the family (2^16 valuations) solves through the CLI with
  # the graphblas engine and the default one alike: the same verdict.
  add_test(NAME Evasiongen.WritesASpecThatGr1xSolves
           COMMAND sh -c "'$<TARGET_FILE:gr1x_evasiongen>' 4 8 > evasion-4-8.slugsin && '$<TARGET_FILE:gr1x>' solve evasion-4-8.slugsin --stats; a=$?; '$<TARGET_FILE:gr1x>' solve evasion-4-8.slugsin --engine graphblas; b=$?; echo verdicts $a $b; test $a -eq $b && { test $a -eq 10 || test $a -eq 20; }")
endif()

# Process wall time including start-up (scripts/bench_startup.sh).
add_executable(gr1x_spawn_time tools/spawn_time.cpp)
set_target_properties(gr1x_spawn_time PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
