# save_client: what the `save` CLI is made of, reusable by tests.
add_library(save_client STATIC channel.cc health_command.cc explore_command.cc nbv_command.cc oracle_command.cc oracle.cc benchmark_command.cc benchmark.cc sweep.cc figures.cc episode_map.cc teleop_command.cc load_command.cc strategies.cc episode_setup.cc episode.cc map_profiles.cc server_process.cc relay.cc world_command.cc)
target_include_directories(save_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(save_client PUBLIC save_common save_proto save_health_proto save_metrics save_sim_core)
target_compile_definitions(save_client PRIVATE SAVE_DEFAULT_WORLDS_DIR="${SAVE_DATA_DIR}/worlds")
save_warnings(save_client)

add_executable(save main.cc)
target_link_libraries(save PRIVATE save_client)
save_warnings(save)

# save_metrics: ORI and ONI, free of gRPC, for the CLI and the unit tests.
add_library(save_metrics STATIC metrics.cc)
target_include_directories(save_metrics PUBLIC ${PROJECT_SOURCE_DIR})
save_warnings(save_metrics)
