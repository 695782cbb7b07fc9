save_test(servers_test SOURCES servers_test.cc LIBS save_client LABELS integration)
target_compile_definitions(servers_test PRIVATE
  SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>"
  SAVE_CLI_BIN="$<TARGET_FILE:save>")
add_dependencies(servers_test save-planner save-sim save)
