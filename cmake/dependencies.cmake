# The eight design-card packages, found as Debian bookworm ships them (the comment on
# each line says why it is found this way).
# Nothing is vendored or downloaded. Every third-party library is reached through a
# save::<name> interface target so that the work-arounds live here only.

find_package(Protobuf REQUIRED)          # CMake's FindProtobuf: Debian has no protobuf config
find_package(gRPC CONFIG REQUIRED)       # gRPC::grpc++, gRPC::grpc++_reflection, gRPC::grpc_cpp_plugin
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)           # OCTOMAP_INCLUDE_DIRS / OCTOMAP_LIBRARIES
find_package(fcl REQUIRED)               # target fcl (deps ccd, Eigen3, octomap)
find_package(ompl REQUIRED)              # only for OMPL_INCLUDE_DIRS, see below
find_package(Bullet REQUIRED)            # CMake's FindBullet: Bullet's own config is broken
find_package(GTest REQUIRED)
find_package(yaml-cpp REQUIRED)          # configuration and world files
find_package(assimp REQUIRED)            # assimp::assimp: COLLADA and STL meshes (sim/world/mesh_file.cc only)
find_package(sdformat12 REQUIRED)        # sdformat12::sdformat12: Gazebo SDF worlds (sim/world/sdf_world.cc only)
find_package(Threads REQUIRED)

add_library(save_dep_octomap INTERFACE)
target_include_directories(save_dep_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(save_dep_octomap INTERFACE ${OCTOMAP_LIBRARIES})
add_library(save::octomap ALIAS save_dep_octomap)

add_library(save_dep_fcl INTERFACE)
target_link_libraries(save_dep_fcl INTERFACE fcl save::octomap)
add_library(save::fcl ALIAS save_dep_fcl)

# OMPL_LIBRARIES names boost dev symlinks that libompl-dev does not install; libompl.so
# already carries DT_NEEDED entries for the boost runtime libraries, so link it alone.
# Its pkg-config file forces -std=c++14, so it is not used either.
find_library(SAVE_OMPL_LIBRARY NAMES ompl REQUIRED)
add_library(save_dep_ompl INTERFACE)
target_include_directories(save_dep_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(save_dep_ompl INTERFACE ${SAVE_OMPL_LIBRARY} Eigen3::Eigen)
add_library(save::ompl ALIAS save_dep_ompl)

# Single-precision Bullet (the float libraries FindBullet returns): BT_USE_DOUBLE_PRECISION
# must stay undefined everywhere or btVector3's layout changes silently.
add_library(save_dep_bullet INTERFACE)
target_include_directories(save_dep_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(save_dep_bullet INTERFACE ${BULLET_LIBRARIES})
add_library(save::bullet ALIAS save_dep_bullet)

add_library(save_dep_grpc INTERFACE)
target_link_libraries(save_dep_grpc INTERFACE gRPC::grpc++ gRPC::grpc++_reflection protobuf::libprotobuf)
add_library(save::grpc ALIAS save_dep_grpc)

find_program(SAVE_GRPC_PYTHON_PLUGIN grpc_python_plugin)
find_file(SAVE_HEALTH_PROTO grpc/health/v1/health.proto PATHS /usr/share/grpc-proto NO_DEFAULT_PATH REQUIRED)
get_filename_component(SAVE_GRPC_PROTO_ROOT ${SAVE_HEALTH_PROTO} DIRECTORY)
get_filename_component(SAVE_GRPC_PROTO_ROOT ${SAVE_GRPC_PROTO_ROOT}/../../.. ABSOLUTE)
