#include "client/episode_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "client/benchmark.h"

namespace save::client {
namespace {

struct Layer {
  std::string file;   // under DIR/map/
  std::string text;
  std::string plot;   // the plot clause, the file's name left out
};

/* The poses at distinct positions (to the centimetre), in their first order: decisions
   of one object repeat their candidates. */
std::vector<Pose2D> Distinct(const std::vector<Pose2D>& poses) {
  std::set<std::pair<long, long>> seen;
  std::vector<Pose2D> out;
  for (const Pose2D& p : poses) {
    if (seen.insert({std::lround(p.x * 100), std::lround(p.y * 100)}).second) out.push_back(p);
  }
  return out;
}

}  // namespace

bool WriteEpisodeMap(const EpisodeMap& map, const std::string& dir, std::string* error) {
  const KeyMath keys(map.resolution_m);
  const auto column = [](const VoxelKey& k) { return (uint32_t(k.x) << 16) | k.y; };
  // Objects: each one's truth columns, with its reconstruction.
  std::set<uint32_t> object_columns;
  std::ostringstream objects;
  objects << std::setprecision(6);
  objects << "# x y reconstruction\n";
  for (const EpisodeMap::Object& o : map.objects) {
    std::set<uint32_t> columns;
    for (const VoxelKey& k : o.truth) columns.insert(column(k));
    for (const uint32_t c : columns) {
      objects << keys.ToCoord(uint16_t(c >> 16)) << ' ' << keys.ToCoord(uint16_t(c & 0xFFFF)) << ' ' << o.reconstruction
              << '\n';
    }
    object_columns.insert(columns.begin(), columns.end());
  }
  // Walls: occupied columns above the floor voxel that hold no object.
  uint16_t floor_key = 0;
  keys.ToKey(0.0, &floor_key);
  std::set<uint32_t> walls;
  for (const VoxelKey& k : map.occupied) {
    if (k.z > floor_key && object_columns.count(column(k)) == 0) walls.insert(column(k));
  }
  std::ostringstream wall_text;
  wall_text << std::setprecision(6) << "# x y\n";
  for (const uint32_t c : walls) wall_text << keys.ToCoord(uint16_t(c >> 16)) << ' ' << keys.ToCoord(uint16_t(c & 0xFFFF)) << '\n';
  const auto poses = [](const std::vector<Pose2D>& list) {
    std::ostringstream o;
    o << std::setprecision(6) << "# x y yaw\n";
    for (const Pose2D& p : list) o << p.x << ' ' << p.y << ' ' << p.yaw << '\n';
    return o.str();
  };
  std::ostringstream frontiers;
  frontiers << std::setprecision(6) << "# x y cells why\n";
  for (const EpisodeMap::Frontier& f : map.frontiers_left) {
    frontiers << f.x << ' ' << f.y << ' ' << f.cells << " \"" << f.why << "\"\n";
  }
  const std::vector<Layer> layers = {
      {"walls.dat", wall_text.str(), "using 1:2 with points pt 5 ps 0.35 lc rgb '#4d4d4d' title 'occupied in the map'"},
      {"objects.dat", objects.str(),
       "using 1:2:3 with points pt 5 ps 0.35 lc palette title 'objects (truth), coloured by reconstruction'"},
      {"path.dat", poses(map.trajectory), "using 1:2 with lines lw 1.5 lc rgb '#2166ac' title 'path'"},
      {"object_views.dat", poses(map.object_views),
       "using 1:2:(0.35*cos($3)):(0.35*sin($3)) with vectors head filled size 0.08,25 lw 1.5 lc rgb '#000000' "
       "title 'object views reached'"},
      {"frontier_goals.dat", poses(map.frontier_goals),
       "using 1:2:(0.35*cos($3)):(0.35*sin($3)) with vectors head filled size 0.08,25 lw 1.5 lc rgb '#0571b0' "
       "title 'frontier goals reached'"},
      {"unreachable.dat", poses(Distinct(map.unreachable)), "using 1:2 with points pt 2 ps 0.4 lc rgb '#f4a582' "
                                                   "title 'candidates that failed a reachability check'"},
      {"frontiers.dat", frontiers.str(),
       "using 1:2 with points pt 6 ps 2.5 lw 2 lc rgb '#7b3294' title 'frontiers left', '' using 1:2:4 with labels "
       "offset 0,1.4 font ',8' tc rgb '#7b3294' notitle"},
  };
  std::error_code ec;
  const std::filesystem::path base = std::filesystem::path(dir) / "map";
  std::filesystem::create_directories(base, ec);
  if (ec) {
    *error = "cannot create " + base.string() + ": " + ec.message();
    return false;
  }
  // The frame: the map, the robot's poses and the frontiers with a margin, the image 90
  // pixels to the metre.
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  const auto extend = [&](double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  };
  for (const uint32_t c : walls) extend(keys.ToCoord(uint16_t(c >> 16)), keys.ToCoord(uint16_t(c & 0xFFFF)));
  for (const uint32_t c : object_columns) extend(keys.ToCoord(uint16_t(c >> 16)), keys.ToCoord(uint16_t(c & 0xFFFF)));
  // The candidates that failed are left out of it: many of them lie outside the world.
  for (const auto* list : {&map.trajectory, &map.object_views, &map.frontier_goals}) {
    for (const Pose2D& p : *list) extend(p.x, p.y);
  }
  for (const EpisodeMap::Frontier& f : map.frontiers_left) extend(f.x, f.y);
  if (x0 > x1) x0 = y0 = -1, x1 = y1 = 1;   // nothing at all: a 2 m frame
  x0 -= 0.5, y0 -= 0.5, x1 += 0.5, y1 += 0.5;
  const int width = std::clamp(static_cast<int>((x1 - x0) * 90) + 260, 600, 2400);
  const int height = std::clamp(static_cast<int>((y1 - y0) * 90) + 160, 400, 2400);
  std::ostringstream gp;
  gp << std::setprecision(6) << "set terminal pngcairo noenhanced size " << width << ',' << height << " font ',10'\n"
     << "set output 'map.png'\nset title " << Quote(map.title) << "\nset size ratio -1\n"
     << "set xrange [" << x0 << ':' << x1 << "]\nset yrange [" << y0 << ':' << y1 << "]\n"
     << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset grid front lc rgb '#dddddd'\n"
     << "set palette defined (0 '#d7191c', 0.5 '#fdae61', 1 '#1a9641')\nset cbrange [0:1]\n"
     << "set cblabel 'object reconstruction (perceived / truth voxels)'\n"
     << "set key outside bottom center horizontal font ',9'\n";
  std::string plot;
  for (const Layer& layer : layers) {
    std::ofstream out(base / layer.file);
    out << layer.text;
    if (!out) {
      *error = "cannot write " + (base / layer.file).string();
      return false;
    }
    if (layer.text.find('\n') + 1 == layer.text.size()) continue;   // the header alone: nothing to draw
    plot += (plot.empty() ? "plot " : ", \\\n     ") + Quote("map/" + layer.file) + " " + layer.plot;
  }
  gp << (plot.empty() ? "plot 0 notitle" : plot) << '\n';
  std::ofstream script(base / "map.gp");
  script << gp.str();
  if (!script) {
    *error = "cannot write " + (base / "map.gp").string();
    return false;
  }
  return true;
}

bool DrawEpisodeMap(const std::string& dir, std::string* error) {
  const std::string script = (std::filesystem::path(dir) / "map" / "map.gp").string();
  if (!std::filesystem::exists(script)) {
    *error = script + " is missing (written by save explore)";
    return false;
  }
  return RunGnuplot(script, (std::filesystem::path(dir) / "map" / "map.log").string(), dir, error);
}

}  // namespace save::client
