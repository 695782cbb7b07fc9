// Triangle meshes from the files Gazebo models use: COLLADA (.dae), STL and OBJ, read with
// Debian's assimp (its headers stay in mesh_file.cc). Every error throws save::YamlError
// naming the file, so a world with a broken mesh never half-loads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/world/world_spec.h"

namespace save::sim {

/* A mesh larger than this is refused with a message rather than rendered: at 56 bytes a
   triangle in the BVH and the vertices besides, 4 M triangles are about 300 MB. */
inline constexpr size_t kMaxMeshTriangles = 4'000'000;
/* And a file larger than this is refused before it is read. */
inline constexpr uintmax_t kMaxMeshFileBytes = uintmax_t{512} << 20;

/* The triangles of a mesh file in its model frame, every node's transform applied and
   every polygon fanned into triangles; `scale` multiplies each axis (SDF's <scale>).
   COLLADA files are read as Gazebo reads them: their <unit> applied and their <up_axis>
   turned to z up. Throws YamlError for a missing, unreadable or too large file, a file
   without triangles, or one with more than `max_triangles`. */
TriangleMesh LoadMeshFile(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                          size_t max_triangles = kMaxMeshTriangles);

}  // namespace save::sim
