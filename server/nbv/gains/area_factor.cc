// area-factor (Vasquez-Gomez): the rays that hit the box are classed occupied (the first
// known in-box voxel is occupied), occlusion-plane (the first in-box voxel is unknown and
// next to an occupied one) or other; the gain is f_0.2(x_o) + f_0.8(x_p) of their shares.
#include "server/nbv/gain_walk.h"

namespace save::planner {
namespace {

struct AreaFactorMetric {
  static constexpr bool kNeedsEntropy = false;
  int ray_class = 0;   // 1 occupied, 2 occlusion plane
  int rays_in_box = 0, occupied_rays = 0, plane_rays = 0;
  void InBox(const InBoxVoxel& v, const SemanticMap& map) {
    if (v.first_in_box && v.state == VoxelState::kUnknown && NextToOccupied(map, v.key)) ray_class = 2;
    if (!v.seen_known_in_box && v.state == VoxelState::kOccupied && ray_class == 0) ray_class = 1;
  }
  void EndRay(const RayOutcome& ray) {
    if (ray.hit_box) ++rays_in_box;
    if (ray_class == 1) ++occupied_rays;
    if (ray_class == 2) ++plane_rays;
    ray_class = 0;
  }
  double Result() const {
    if (rays_in_box == 0) return 0.0;
    return AreaFactor(double(occupied_rays) / rays_in_box, 0.2) + AreaFactor(double(plane_rays) / rays_in_box, 0.8);
  }
};

}  // namespace

GainMetricInfo AreaFactorGain() {
  return GainMetricOf<AreaFactorMetric>("area-factor",
                                        "Vasquez-Gomez's area factor of the occupied and occlusion-plane rays");
}

}  // namespace save::planner
