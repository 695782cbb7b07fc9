#include "sim/truth/world_compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sim/truth/ground_truth.h"

namespace save::sim {
namespace {

struct Footprint {
  std::set<uint32_t> cells;   // x key << 16 | y key
  uint64_t voxels = 0;
  double cx = 0.0, cy = 0.0;
};

std::map<uint32_t, Footprint> Footprints(const WorldSpec& world, double resolution) {
  std::map<uint32_t, Footprint> out;
  const KeyMath keys(resolution);
  for (const ObjectSurface& s : SurfaceVoxels(world, resolution, {})) {
    Footprint& f = out[s.instance_id];
    f.voxels = s.keys.size();
    for (const VoxelKey& k : s.keys) f.cells.insert(uint32_t(k.x) << 16 | k.y);
    for (const uint32_t c : f.cells) {
      f.cx += keys.ToCoord(uint16_t(c >> 16));
      f.cy += keys.ToCoord(uint16_t(c & 0xFFFF));
    }
    if (!f.cells.empty()) {
      f.cx /= double(f.cells.size());
      f.cy /= double(f.cells.size());
    }
  }
  return out;
}

}  // namespace

WorldComparison CompareWorlds(const WorldSpec& a, const WorldSpec& b, double resolution_m) {
  const std::map<uint32_t, Footprint> fa = Footprints(a, resolution_m), fb = Footprints(b, resolution_m);
  std::map<std::string, const ObjectSpec*> by_name;
  for (const ObjectSpec& o : b.objects) by_name[o.name] = &o;
  WorldComparison result;
  std::set<std::string> seen;
  for (const ObjectSpec& o : a.objects) {
    const auto it = by_name.find(o.name);
    if (it == by_name.end()) {
      result.only_a.push_back(o.name);
      continue;
    }
    seen.insert(o.name);
    const Footprint& x = fa.at(o.id);
    const Footprint& y = fb.at(it->second->id);
    size_t common = 0;
    for (const uint32_t c : x.cells) common += y.cells.count(c);
    const size_t all = x.cells.size() + y.cells.size() - common;
    ObjectComparison row;
    row.name = o.name;
    row.class_a = o.class_name;
    row.class_b = it->second->class_name;
    row.truth_a = x.voxels;
    row.truth_b = y.voxels;
    row.footprint_iou = all == 0 ? 0.0 : double(common) / double(all);
    row.centre_offset_m = std::hypot(x.cx - y.cx, x.cy - y.cy);
    result.matched.push_back(std::move(row));
  }
  for (const ObjectSpec& o : b.objects) {
    if (!seen.count(o.name)) result.only_b.push_back(o.name);
  }
  return result;
}

}  // namespace save::sim
