# Fuzz harnesses, one per reader (README.md here). With GR1X_FUZZ (clang)
# each becomes a libFuzzer binary fuzz_<harness>; otherwise each is linked
# with replay_main.cpp and ctest replays its corpus, tests/fuzz/<harness>/.
set(GR1X_FUZZ_HARNESSES slugsin structured_english ltl regions strategy_gr1x_json strategy_slugs_json
    strategy_aut interactive events)
foreach(harness ${GR1X_FUZZ_HARNESSES})
  if(GR1X_FUZZ)
    set(target fuzz_${harness})
    add_executable(${target} ${harness}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target replay_${harness})
    add_executable(${target} ${harness}.cpp replay_main.cpp)
    add_test(NAME fuzz_replay.${harness} COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/${harness})
    set_tests_properties(fuzz_replay.${harness} PROPERTIES TIMEOUT 300)
  endif()
  target_link_libraries(${target} PRIVATE gr1x::exec gr1x::frontend gr1x::solver)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
