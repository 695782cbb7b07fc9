add_library(save_bench_proto STATIC packed_cloud.proto)
target_link_libraries(save_bench_proto PUBLIC protobuf::libprotobuf)
set(bench_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${bench_gen})
target_include_directories(save_bench_proto PUBLIC ${bench_gen})
protobuf_generate(TARGET save_bench_proto LANGUAGE cpp IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${bench_gen})

# Benchmarks are compiled into the executable itself so that their static registrars
# are never dropped by the linker.
add_executable(save-bench main.cc bench_registry.cc api_cloud_bench.cc sim_capture_bench.cc map_integrate_bench.cc nbv_bench.cc explore_bench.cc metrics_bench.cc)
target_include_directories(save-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(save-bench PRIVATE save_common save_planner_service save_sim_core save_bench_proto save::octomap)
target_compile_definitions(save-bench PRIVATE SAVE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                                              SAVE_ONTOLOGY_FILE="${PROJECT_SOURCE_DIR}/ontology/typical_sizes.yaml")
save_warnings(save-bench)

# Every benchmark's answers agree with its baseline's (one run each; its times are not
# judged here: timed assertions do not belong in tests).
add_test(NAME bench_agree COMMAND save-bench --repeats 1 --warmup 0)
set_tests_properties(bench_agree PROPERTIES LABELS integration TIMEOUT 300)
