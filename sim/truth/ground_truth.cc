#include "sim/truth/ground_truth.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace save::sim {
namespace {

class KeyCollector {
 public:
  KeyCollector(const PlacedPose& pose, double resolution) : pose_(pose), keys_of_(resolution) {}
  void Add(const Eigen::Vector3d& p_M) {
    const Eigen::Vector3d p = pose_.ToWorld(p_M);
    VoxelKey k;
    if (keys_of_.ToKey(p.x(), p.y(), p.z(), &k)) keys_.push_back(k);   // else beyond the key range: no voxel
  }
  std::vector<VoxelKey> Take() {
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    return std::move(keys_);
  }

 private:
  PlacedPose pose_;
  KeyMath keys_of_;
  std::vector<VoxelKey> keys_;
};

int Steps(double length, double spacing) { return std::max(1, static_cast<int>(std::ceil(length / spacing))); }

/* Samples the parallelogram origin + s * u + t * v, s, t in [0, 1]. */
void SampleQuad(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double spacing,
                KeyCollector* out) {
  const int nu = Steps(u.norm(), spacing), nv = Steps(v.norm(), spacing);
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) out->Add(origin + (double(i) / nu) * u + (double(j) / nv) * v);
  }
}

/* The six faces of the box spanned by the edges ex, ey, ez from its corner lo. */
void SampleBoxFaces(const Eigen::Vector3d& lo, const Eigen::Vector3d& ex, const Eigen::Vector3d& ey,
                    const Eigen::Vector3d& ez, double spacing, KeyCollector* out) {
  SampleQuad(lo, ex, ey, spacing, out);
  SampleQuad(lo + ez, ex, ey, spacing, out);
  SampleQuad(lo, ex, ez, spacing, out);
  SampleQuad(lo + ey, ex, ez, spacing, out);
  SampleQuad(lo, ey, ez, spacing, out);
  SampleQuad(lo + ex, ey, ez, spacing, out);
}

void SampleBox(const Part& part, double spacing, KeyCollector* out) {
  const Eigen::Vector3d lo = part.box_min_M, size = part.box_max_M - part.box_min_M;
  SampleBoxFaces(lo, {size.x(), 0, 0}, {0, size.y(), 0}, {0, 0, size.z()}, spacing, out);
}

void SampleCylinder(const Part& part, double spacing, KeyCollector* out) {
  const double r = part.radius_m;
  const int around = Steps(2 * 3.14159265358979323846 * r, spacing);
  const int up = Steps(part.z_max_m - part.z_min_m, spacing);
  const int rings = Steps(r, spacing);
  for (int a = 0; a < around; ++a) {
    const double angle = 2 * 3.14159265358979323846 * a / around;
    const double c = std::cos(angle), s = std::sin(angle);
    for (int k = 0; k <= up; ++k) {
      const double z = part.z_min_m + (part.z_max_m - part.z_min_m) * k / up;
      out->Add({part.centre_M.x() + r * c, part.centre_M.y() + r * s, z});
    }
    for (int q = 0; q <= rings; ++q) {
      const double rr = r * q / rings;
      out->Add({part.centre_M.x() + rr * c, part.centre_M.y() + rr * s, part.z_min_m});
      out->Add({part.centre_M.x() + rr * c, part.centre_M.y() + rr * s, part.z_max_m});
    }
  }
}

void SampleMesh(const Part& part, double spacing, KeyCollector* out) {
  for (const auto& tri : part.mesh->triangles) {
    const Eigen::Vector3d& a = part.mesh->vertices[tri[0]];
    const Eigen::Vector3d u = part.mesh->vertices[tri[1]] - a, v = part.mesh->vertices[tri[2]] - a;
    const int n = Steps(std::max({u.norm(), v.norm(), (u - v).norm()}), spacing);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) out->Add(a + (double(i) / n) * u + (double(j) / n) * v);
    }
  }
}

/* The six faces of a static box (rotated by its yaw about z). */
void SampleStaticBox(const StaticBox& box, double spacing, KeyCollector* out) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d h = box.half_extents;
  const Eigen::Vector3d lo = box.centre_W + R * -h;
  SampleBoxFaces(lo, R * Eigen::Vector3d(2 * h.x(), 0, 0), R * Eigen::Vector3d(0, 2 * h.y(), 0),
                 R * Eigen::Vector3d(0, 0, 2 * h.z()), spacing, out);
}

}  // namespace

std::vector<VoxelKey> WorldSurfaceVoxels(const WorldSpec& world, double resolution) {
  KeyCollector statics(PlacedPose{}, resolution);
  SampleStaticBox(world.floor, 0.25 * resolution, &statics);
  for (const StaticBox& wall : world.walls) SampleStaticBox(wall, 0.25 * resolution, &statics);
  for (const auto& building : world.structure) {
    Part part;
    part.kind = Part::Kind::kMesh;
    part.mesh = building;
    SampleMesh(part, 0.25 * resolution, &statics);
  }
  std::vector<VoxelKey> keys = statics.Take();
  for (const ObjectSurface& o : SurfaceVoxels(world, resolution, {})) keys.insert(keys.end(), o.keys.begin(), o.keys.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

std::vector<ObjectSurface> SurfaceVoxels(const WorldSpec& world, double resolution, const std::vector<uint32_t>& ids) {
  const double spacing = 0.25 * resolution;
  std::vector<ObjectSurface> result;
  for (const ObjectSpec& object : world.objects) {
    if (!ids.empty() && std::find(ids.begin(), ids.end(), object.id) == ids.end()) continue;
    KeyCollector collector(object.pose, resolution);
    for (const Part& part : object.model->parts) {
      switch (part.kind) {
        case Part::Kind::kBox: SampleBox(part, spacing, &collector); break;
        case Part::Kind::kCylinder: SampleCylinder(part, spacing, &collector); break;
        case Part::Kind::kMesh: SampleMesh(part, spacing, &collector); break;
      }
    }
    result.push_back({object.id, collector.Take()});
  }
  return result;
}

}  // namespace save::sim
