# save_planner_core: the planner's logic, with no gRPC in it.
add_library(save_planner_core STATIC model/exploration_state.cc model/session_config.cc session/session.cc session/session_store.cc
  map/semantic_map.cc map/nav_grid.cc map/octree_io.cc map/frontiers.cc explore/frontier_goals.cc
  ontology/ontology.cc nbv/view_geometry.cc nbv/info_gain.cc nbv/occlusion_grid.cc nbv/next_best_view.cc
  nbv/nbv_parameters.cc nbv/strategy.cc nbv/strategies/builtin.cc nbv/strategies/save.cc nbv/strategies/ave.cc
  nbv/strategies/frontier.cc nbv/strategies/save_plus.cc nbv/gains/builtin.cc nbv/gains/unobserved_voxel.cc nbv/gains/visible_surface.cc nbv/gains/occlusion_aware.cc
  nbv/gains/average_entropy.cc nbv/gains/rear_side_voxel.cc nbv/gains/rear_side_entropy.cc nbv/gains/proximity_count.cc
  nbv/gains/area_factor.cc
  reach/footprint_checker.cc reach/grid_reach.cc reach/path_planner.cc reach/goal_reacher.cc)
target_include_directories(save_planner_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(save_planner_core PUBLIC save_common Eigen3::Eigen PRIVATE save::octomap save::fcl save::ompl)
save_warnings(save_planner_core)

# save_planner_api: save.v1 requests checked and turned into core structs, and back.
add_library(save_planner_api STATIC api/planner_requests.cc api/cloud_assembler.cc api/map_messages.cc
            api/nbv_messages.cc)
target_link_libraries(save_planner_api PUBLIC save_planner_core save_rpc)
save_warnings(save_planner_api)

# save_planner_store: the data dir (journals and snapshots), so sessions survive a crash.
add_library(save_planner_store STATIC store/record_file.cc store/session_codec.cc store/data_dir.cc)
target_link_libraries(save_planner_store PUBLIC save_planner_api)
save_warnings(save_planner_store)

# save_planner_service: the thin gRPC layer over the core.
add_library(save_planner_service STATIC service/planner_service.cc service/planner_config.cc service/planner_main.cc)
target_link_libraries(save_planner_service PUBLIC save_planner_store save_planner_api)
target_compile_definitions(save_planner_service PRIVATE SAVE_DEFAULT_ONTOLOGY="${SAVE_DATA_DIR}/ontology/typical_sizes.yaml")
save_warnings(save_planner_service)

add_executable(save-planner main.cc)
target_link_libraries(save-planner PRIVATE save_planner_service)
save_warnings(save-planner)
