# save_sim_core: the simulator, with no gRPC in it. Bullet's headers stay in bullet_world.cc.
add_library(save_sim_core STATIC
  world/world_loader.cc world/ray_caster.cc world/bullet_world.cc
  sensors/depth_camera.cc sensors/laser_scanner.cc
  robot/motion.cc truth/ground_truth.cc truth/visibility_oracle.cc simulator.cc)
target_include_directories(save_sim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(save_sim_core PUBLIC save_common Eigen3::Eigen PRIVATE save::bullet)
save_warnings(save_sim_core)

# save_sim_service: the thin gRPC layer of the simulator.
add_library(save_sim_service STATIC service/simulator_service.cc)
target_link_libraries(save_sim_service PUBLIC save_sim_core save_rpc)
save_warnings(save_sim_service)

add_executable(save-sim main.cc)
target_compile_definitions(save-sim PRIVATE SAVE_DEFAULT_WORLDS_DIR="${SAVE_DATA_DIR}/worlds")
target_link_libraries(save-sim PRIVATE save_sim_service)
save_warnings(save-sim)
