// Small worlds written to a temporary directory for the simulator's unit tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace save::sim::testing {

/* A fresh directory with a models/ subdirectory; files are written with Write(). */
class TempWorldDir {
 public:
  // The process id in the name: ctest runs each test of a fixture as its own process,
  // two at a time, and a shared directory would be removed under the other's feet.
  explicit TempWorldDir(const std::string& name)
      : dir_(std::filesystem::path(::testing::TempDir()) / ("sim_world_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "models");
  }
  ~TempWorldDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  TempWorldDir(const TempWorldDir&) = delete;
  TempWorldDir& operator=(const TempWorldDir&) = delete;
  std::string Write(const std::string& relative, const std::string& text) const {
    const auto path = dir_ / relative;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string path() const { return dir_.string(); }

 private:
  std::filesystem::path dir_;
};

/* The walls of a room 6 x 4 m, inner faces at x = -2, 4 and y = -2, 2 (0.15 m thick). */
inline std::string SixByFourRoomWalls() {
  return "walls:\n"
         "  segments:\n"
         "    - {from: [-2.075, -2.075], to: [4.075, -2.075]}\n"
         "    - {from: [4.075, -2.075], to: [4.075, 2.075]}\n"
         "    - {from: [4.075, 2.075], to: [-2.075, 2.075]}\n"
         "    - {from: [-2.075, 2.075], to: [-2.075, -2.075]}\n";
}

/* A 1 m cube model and a room 6 x 4 m with the cube's face 2 m in front of the spawn:
   the cube (id 7) spans x [2, 3], y [-0.5, 0.5], z [0, 1]. */
inline std::string WriteCubeRoom(const TempWorldDir& dir) {
  dir.Write("models/cube.yaml",
            "model: cube\nclass: crate\nbox: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}\n"
            "parts:\n  - {box: {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}}\n");
  return dir.Write("cube_room.yaml",
                   "name: cube_room\n"
                   "description: a cube in a room\n" +
                       SixByFourRoomWalls() +
                       "objects:\n"
                   "  - {id: 7, name: the_cube, model: cube, pose: [2.5, 0.0, 0.0, 0.0]}\n");
}

}  // namespace save::sim::testing
