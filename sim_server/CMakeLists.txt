# save_sim_service: the thin gRPC layer of the simulator.
add_library(save_sim_service STATIC service/simulator_service.cc)
target_link_libraries(save_sim_service PUBLIC save_sim_core save_rpc)
save_warnings(save_sim_service)

add_executable(save-sim main.cc)
target_compile_definitions(save-sim PRIVATE SAVE_DEFAULT_WORLDS_DIR="${SAVE_DATA_DIR}/worlds")
target_link_libraries(save-sim PRIVATE save_sim_service)
save_warnings(save-sim)
