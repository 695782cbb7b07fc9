# Debian's Python (the one that sees python3-grpcio), never the python3 on PATH.
set(SAVE_DEBIAN_PYTHON /usr/bin/python3)
add_test(NAME python_interop
  COMMAND ${SAVE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          $<TARGET_FILE:save-planner> $<TARGET_FILE:save-sim> ${PROJECT_SOURCE_DIR}/proto
          ${SAVE_GRPC_PROTO_ROOT} ${SAVE_GRPC_PYTHON_PLUGIN})
set_tests_properties(python_interop PROPERTIES LABELS integration TIMEOUT 120)

# docs/api.md is generated from the protos; this fails when someone forgot to regenerate.
add_test(NAME api_doc_current COMMAND ${SAVE_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/gen_api_doc.py --check)
set_tests_properties(api_doc_current PROPERTIES LABELS unit)

# docs/strategies.md is the planner's own --list-strategies output.
add_test(NAME strategies_doc_current COMMAND ${PROJECT_SOURCE_DIR}/scripts/gen_strategies_doc $<TARGET_FILE:save-planner> --check)
set_tests_properties(strategies_doc_current PROPERTIES LABELS unit)

# No #include runs from a lower layer back up (docs/architecture.md, "Layers").
add_test(NAME layers COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers)
set_tests_properties(layers PROPERTIES LABELS unit)

# A seeded episode gives the same results alone and under two CPU hogs (no wall-clock limit
# decides a path or a score). Serial, so that "alone" means it.
add_test(NAME reproducible_under_load COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-reproducible $<TARGET_FILE:save>)
set_tests_properties(reproducible_under_load PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)
