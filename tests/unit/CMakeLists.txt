save_test(common_test SOURCES flags_test.cc yaml_file_test.cc validate_test.cc cloud_chunks_test.cc watchdog_test.cc parallel_test.cc
          LIBS save_rpc LABELS unit)
save_test(planner_service_test SOURCES session_store_test.cc cloud_assembler_test.cc planner_requests_test.cc
          LIBS save_planner_service LABELS unit)
save_test(sim_service_test SOURCES sim_requests_test.cc LIBS save_sim_service LABELS unit)
save_test(sim_core_test SOURCES sim_world_test.cc sdf_world_test.cc sim_sensors_test.cc sim_motion_test.cc worlds_test.cc
          visibility_oracle_test.cc
          LIBS save_sim_core save::octomap LABELS unit)
target_compile_definitions(sim_core_test PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                                                 SAVE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

save_test(semantic_map_test SOURCES semantic_map_test.cc LIBS save_planner_service save_sim_core save::octomap LABELS unit)
target_compile_definitions(semantic_map_test PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")

save_test(nbv_core_test SOURCES nbv_core_test.cc strategy_registry_test.cc LIBS save_planner_core save_example_plugins LABELS unit)
target_compile_definitions(nbv_core_test PRIVATE SAVE_ONTOLOGY_FILE="${PROJECT_SOURCE_DIR}/ontology/typical_sizes.yaml")

save_test(frontiers_test SOURCES frontiers_test.cc LIBS save_planner_core save_sim_core LABELS unit)
target_compile_definitions(frontiers_test PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
save_test(frontier_goals_test SOURCES frontier_goals_test.cc reach_test.cc LIBS save_planner_core LABELS unit)
save_test(metrics_test SOURCES metrics_test.cc LIBS save_metrics LABELS unit)
save_test(benchmark_report_test SOURCES benchmark_report_test.cc LIBS save_client LABELS unit)
save_test(sweep_test SOURCES sweep_test.cc LIBS save_client LABELS unit)
save_test(octree_io_test SOURCES octree_io_test.cc LIBS save_planner_core save_sim_core save::octomap LABELS unit)
target_compile_definitions(octree_io_test PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
save_test(data_dir_test SOURCES data_dir_test.cc LIBS save_planner_store save_sim_core LABELS unit)
target_compile_definitions(data_dir_test PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                                                 SAVE_ONTOLOGY_FILE="${PROJECT_SOURCE_DIR}/ontology/typical_sizes.yaml")
