# save_common: code both servers and the client share, with no gRPC in it.
add_library(save_common STATIC flags.cc log.cc yaml_file.cc planner_listing.cc)
target_include_directories(save_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(save_common PUBLIC yaml-cpp Threads::Threads)
save_warnings(save_common)

# save_rpc: the gRPC side both servers share: hosting, validation, model conversion.
add_library(save_rpc STATIC rpc/service_host.cc rpc/server_main.cc rpc/call_pool.cc rpc/watchdog.cc rpc/auth.cc
            rpc/validate.cc rpc/cloud_chunks.cc)
target_link_libraries(save_rpc PUBLIC save_common save_proto)
save_warnings(save_rpc)
