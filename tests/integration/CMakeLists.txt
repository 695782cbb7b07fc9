save_test(servers_test SOURCES servers_test.cc LIBS save_client LABELS integration)
target_compile_definitions(servers_test PRIVATE
  SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>"
  SAVE_CLI_BIN="$<TARGET_FILE:save>")
add_dependencies(servers_test save-planner save-sim save)

save_test(sim_service_integration_test SOURCES sim_service_test.cc LIBS save_client save_sim_core LABELS integration)
target_compile_definitions(sim_service_integration_test PRIVATE
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
  SAVE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(sim_service_integration_test save-sim)

save_test(planner_map_integration_test SOURCES planner_map_test.cc LIBS save_client save_dep_octomap LABELS integration)
target_compile_definitions(planner_map_integration_test PRIVATE SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
add_dependencies(planner_map_integration_test save-planner save-sim)

save_test(nbv_integration_test SOURCES nbv_test.cc LIBS save_client LABELS integration)
target_compile_definitions(nbv_integration_test PRIVATE SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
add_dependencies(nbv_integration_test save-planner save-sim)

save_test(explore_integration_test SOURCES explore_test.cc LIBS save_client save_dep_octomap util LABELS integration)
target_compile_definitions(explore_integration_test PRIVATE SAVE_CLI_BIN="$<TARGET_FILE:save>"
  SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>" SAVE_SIM_BIN="$<TARGET_FILE:save-sim>"
  SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds" SAVE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(explore_integration_test save save-planner save-sim)

save_test(hardening_test SOURCES hardening_test.cc LIBS save_client LABELS integration)
target_compile_definitions(hardening_test PRIVATE SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
add_dependencies(hardening_test save-planner save-sim)

save_test(security_test SOURCES security_test.cc LIBS save_client LABELS integration)
target_compile_definitions(security_test PRIVATE SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_CLI_BIN="$<TARGET_FILE:save>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
  SAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(security_test save-planner save-sim save)

save_test(crash_test SOURCES crash_test.cc LIBS save_client LABELS integration)
target_compile_definitions(crash_test PRIVATE SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner>"
  SAVE_SIM_BIN="$<TARGET_FILE:save-sim>" SAVE_CLI_BIN="$<TARGET_FILE:save>" SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
add_dependencies(crash_test save-planner save-sim save)

save_test(plugin_episode_test SOURCES plugin_episode_test.cc LIBS save_client LABELS integration)
target_compile_definitions(plugin_episode_test PRIVATE SAVE_CLI_BIN="$<TARGET_FILE:save>"
  SAVE_PLANNER_BIN="$<TARGET_FILE:save-planner-example>" SAVE_SIM_BIN="$<TARGET_FILE:save-sim>"
  SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
add_dependencies(plugin_episode_test save save-planner save-planner-example save-sim)
