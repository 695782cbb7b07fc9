// map.png: a top view of an episode's final map (docs/benchmark.md, "The picture of an
// episode"). The episode keeps what it drew on (the map's occupied voxels, the objects'
// truth voxels with how well each is reconstructed, the poses driven, the views reached,
// the candidates that failed a reachability check and the frontiers the last decision
// left); WriteEpisodeMap writes them as gnuplot data under DIR/map/ with the script
// DIR/map/map.gp, and DrawEpisodeMap runs gnuplot on it in DIR, drawing DIR/map.png.
// `save benchmark --collect` redraws from the same files.
//
//   EpisodeMap map = ...;                  // filled by RunEpisode
//   WriteEpisodeMap(map, "runs/office", &error);
//   DrawEpisodeMap("runs/office", &error);   // needs gnuplot
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/pose2d.h"
#include "common/voxel_key.h"

namespace save::client {

struct EpisodeMap {
  std::string title;                    // e.g. "prof_office, S-AvE+: ORI 0.703"
  double resolution_m = 0.05;
  std::vector<VoxelKey> occupied;       // the final map's occupied voxels
  struct Object {
    double reconstruction = 0.0;        // perceived / truth voxels at the end
    std::vector<VoxelKey> truth;        // its ground-truth voxels
  };
  std::vector<Object> objects;
  std::vector<Pose2D> trajectory;       // the base poses driven through, in order
  std::vector<Pose2D> object_views;     // object views reached
  std::vector<Pose2D> frontier_goals;   // frontier goals reached
  std::vector<Pose2D> unreachable;      // candidates of any decision that failed a reachability check
  struct Frontier {
    double x = 0, y = 0;
    uint32_t cells = 0;
    std::string why;                    // "blacklisted", "no viewpoint", "no robot fits", "no path"
  };
  std::vector<Frontier> frontiers_left;   // what the last decision passed over
};

/* Writes DIR/map/{walls,objects,path,object_views,frontier_goals,unreachable,frontiers}.dat
   and DIR/map/map.gp (creating DIR/map). Walls are the occupied columns that hold no
   object's truth voxel; objects are their truth columns with the object's reconstruction,
   which the script colours from red (0) to green (1). False with `error` when a file cannot
   be written. */
bool WriteEpisodeMap(const EpisodeMap& map, const std::string& dir, std::string* error);

/* Runs gnuplot on DIR/map/map.gp in DIR (log: DIR/map/map.log). False with `error` when
   the script is missing or gnuplot fails. */
bool DrawEpisodeMap(const std::string& dir, std::string* error);

}  // namespace save::client
