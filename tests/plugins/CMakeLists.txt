# The example plug-ins (docs/architecture.md) and a planner built with them.
add_library(save_example_plugins STATIC example_plugins.cc)
target_link_libraries(save_example_plugins PUBLIC save_planner_core)
save_warnings(save_example_plugins)

add_executable(save-planner-example custom_planner.cc)
target_link_libraries(save-planner-example PRIVATE save_planner_service save_example_plugins)
save_warnings(save-planner-example)
