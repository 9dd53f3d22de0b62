# A robot's control loop on gr1x::Executor, run by ctest on the shipped mailbot.
add_executable(gr1x_example_mailbot_loop mailbot_loop.cpp)
target_link_libraries(gr1x_example_mailbot_loop PRIVATE gr1x::exec)
set_target_properties(gr1x_example_mailbot_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(GR1X_BUILD_TESTS)
  add_test(NAME Example.MailbotLoopDeliversTheLetter
           COMMAND gr1x_example_mailbot_loop ${PROJECT_SOURCE_DIR}/data/ltlmop/mailbot/dynamicletters_simple.spec)
endif()
