# The main() of every save_test executable.
add_library(save_test_main STATIC support/test_main.cc)
target_link_libraries(save_test_main PUBLIC GTest::gtest)
save_warnings(save_test_main)

add_subdirectory(plugins)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(interop)
