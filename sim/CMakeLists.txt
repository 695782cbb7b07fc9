# save_sim_core: the simulation, with no gRPC in it: worlds, the ray caster and the Bullet
# world, the sensors, the robot's motions, the ground truth and the visibility oracle.
# save-sim's service serves it; the client computes the oracle with it. Bullet's headers
# stay in world/bullet_world.cc, assimp's in world/mesh_file.cc, sdformat's in world/sdf_world.cc.
add_library(save_sim_core STATIC
  world/world_loader.cc world/mesh_file.cc world/sdf_world.cc world/world_writer.cc world/world_flags.cc world/ray_caster.cc world/bullet_world.cc
  sensors/depth_camera.cc sensors/laser_scanner.cc
  robot/motion.cc truth/ground_truth.cc truth/visibility_oracle.cc truth/world_compare.cc simulator.cc)
# The ray caster's packets of rays must compute in each lane what one ray computes alone:
# no fused multiply-adds where the compiler would choose them differently.
set_source_files_properties(world/ray_caster.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(save_sim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(save_sim_core PUBLIC save_common Eigen3::Eigen PRIVATE save::bullet assimp::assimp sdformat12::sdformat12)
target_compile_definitions(save_sim_core PRIVATE SAVE_DEFAULT_CLASS_MAP="${SAVE_DATA_DIR}/ontology/model_classes.yaml")
save_warnings(save_sim_core)
