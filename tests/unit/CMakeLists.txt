save_test(common_test SOURCES flags_test.cc yaml_file_test.cc validate_test.cc cloud_chunks_test.cc
          LIBS save_rpc LABELS unit)
save_test(planner_service_test SOURCES session_store_test.cc cloud_assembler_test.cc planner_requests_test.cc
          LIBS save_planner_service LABELS unit)
save_test(sim_service_test SOURCES sim_requests_test.cc LIBS save_sim_service LABELS unit)
