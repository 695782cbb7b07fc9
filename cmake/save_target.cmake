# Warnings for the project's own code; third-party headers come in as SYSTEM includes.
function(save_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wshadow=local)
  endif()
endfunction()

# save_test(NAME SOURCES... LIBS ...): one GoogleTest executable registered with ctest.
function(save_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  save_warnings(${name})
  # tests/support/test_main.cc: each process's files in a scratch directory, removed when all pass.
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} save_test_main GTest::gtest)
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
