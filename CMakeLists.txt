cmake_minimum_required(VERSION 3.25)
project(save VERSION 0.1.0 DESCRIPTION "S-AvE: semantic active-vision exploration" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache when present: the 2-core machines rebuild the same generated gRPC code often.
find_program(SAVE_CCACHE ccache)
if(SAVE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SAVE_CCACHE})
endif()

option(SAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The libFuzzer targets of tests/fuzz (preset `fuzz`, clang): every decoder of outside
# bytes, instrumented for coverage, under AddressSanitizer and UndefinedBehaviorSanitizer.
option(SAVE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(SAVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SAVE_FUZZ needs clang (the `fuzz` preset uses clang++-15)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the binaries look for worlds/ and ontology/ by default: the source tree for a
# build used in place, the install prefix's share/save for an installed one (the
# container image sets it to /usr/share/save).
set(SAVE_DATA_DIR "${PROJECT_SOURCE_DIR}" CACHE PATH "directory holding worlds/ and ontology/ for the binaries' defaults")

include(cmake/dependencies.cmake)
include(cmake/save_target.cmake)

enable_testing()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(sim)
add_subdirectory(sim_server)
add_subdirectory(client)
add_subdirectory(bench)
add_subdirectory(tests)
if(SAVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# `cmake --install`: the three programs, and the worlds and ontology they default to.
install(TARGETS save save-planner save-sim RUNTIME DESTINATION bin)
install(DIRECTORY worlds ontology DESTINATION share/save)
