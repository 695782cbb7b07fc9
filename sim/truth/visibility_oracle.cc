#include "sim/truth/visibility_oracle.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "common/parallel.h"
#include "sim/sensors/depth_camera.h"
#include "sim/world/bullet_world.h"
#include "sim/world/ray_caster.h"

namespace save::sim {
namespace {

// Bumped whenever the computation changes, so older cache entries no longer match.
constexpr char kMagic[] = "save-visibility 3";   // 3: rendered by DepthCamera

/* Every object's truth voxels in one table: the packed key -> the (object, key) slots
   that hold it (a voxel two objects pass through belongs to both). */
class TruthIndex {
 public:
  explicit TruthIndex(const std::vector<ObjectSurface>& surfaces) {
    for (size_t o = 0; o < surfaces.size(); ++o) {
      offsets_.push_back(slots_.size());
      for (const VoxelKey& k : surfaces[o].keys) {
        by_key_.emplace(k.Pack(), 0);
        slots_.push_back(k.Pack());
      }
    }
    offsets_.push_back(slots_.size());
    // Group the slots of each key: the map holds the first of a run in `runs_`.
    std::vector<uint32_t> order(slots_.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return slots_[a] < slots_[b]; });
    for (size_t i = 0; i < order.size(); ++i) {
      if (i == 0 || slots_[order[i]] != slots_[order[i - 1]]) by_key_[slots_[order[i]]] = static_cast<uint32_t>(runs_.size());
      runs_.push_back(order[i]);
    }
    sorted_keys_.resize(runs_.size());
    for (size_t i = 0; i < runs_.size(); ++i) sorted_keys_[i] = slots_[runs_[i]];
  }

  size_t size() const { return slots_.size(); }
  size_t object_begin(size_t o) const { return offsets_[o]; }

  /* Marks every slot of `key` in `seen`. */
  void Mark(uint64_t key, std::vector<uint8_t>* seen) const {
    const auto it = by_key_.find(key);
    if (it == by_key_.end()) return;
    for (size_t r = it->second; r < runs_.size() && sorted_keys_[r] == key; ++r) (*seen)[runs_[r]] = 1;
  }

 private:
  std::vector<uint64_t> slots_;         // packed keys, object after object
  std::vector<size_t> offsets_;         // first slot of each object
  std::vector<uint32_t> runs_;          // slot indices sorted by key
  std::vector<uint64_t> sorted_keys_;   // the key of each entry of runs_
  std::unordered_map<uint64_t, uint32_t> by_key_;
};

/* The reachable cells' centres, flood-filled from the spawn. */
struct Reach {
  std::vector<Pose2D> positions;   // on the pose lattice
  uint64_t reachable_cells = 0;
};

Reach ReachableFloor(const WorldSpec& world, const VisibilityOptions& options) {
  const BulletWorld bullet(world, world.robot);
  const Aabb3 bounds = world.Bounds();
  const double step = options.connect_step_m;
  const int nx = std::max(1, static_cast<int>(std::ceil((bounds.max.x() - bounds.min.x()) / step)));
  const int ny = std::max(1, static_cast<int>(std::ceil((bounds.max.y() - bounds.min.y()) / step)));
  if (static_cast<double>(nx) * ny > 64e6) throw std::invalid_argument("connect_step_m is too fine for the world's size");
  const auto centre = [&](int ix, int iy) {
    return Pose2D{bounds.min.x() + (ix + 0.5) * step, bounds.min.y() + (iy + 0.5) * step, 0.0};
  };
  const bool round = world.robot.footprint.shape == Footprint::Shape::kCircle;
  const int yaws = round ? 1 : options.yaw_steps;
  const auto free_at = [&](Pose2D p) {
    for (int k = 0; k < yaws; ++k) {
      p.yaw = 2.0 * kPi * k / yaws;
      if (bullet.FootprintContact(p) != -1) return false;
    }
    return true;
  };
  // 0 unknown, 1 free, 2 blocked, 3 reached.
  std::vector<uint8_t> state(static_cast<size_t>(nx) * ny, 0);
  const auto cell_state = [&](int ix, int iy) -> uint8_t& {
    uint8_t& s = state[static_cast<size_t>(iy) * nx + ix];
    if (s == 0) s = free_at(centre(ix, iy)) ? 1 : 2;
    return s;
  };
  const Pose2D spawn = world.spawn;
  if (bullet.FootprintContact(spawn) != -1) throw std::runtime_error("the spawn of world '" + world.name + "' is in collision");
  int sx = std::clamp(static_cast<int>(std::floor((spawn.x - bounds.min.x()) / step)), 0, nx - 1);
  int sy = std::clamp(static_cast<int>(std::floor((spawn.y - bounds.min.y()) / step)), 0, ny - 1);
  // The spawn's cell centre may touch what the spawn does not: take the nearest free cell.
  if (cell_state(sx, sy) != 1) {
    // The free cell whose centre is nearest the spawn, within 4 cells.
    double best = std::numeric_limits<double>::infinity();
    int bx = -1, by = -1;
    for (int dy = -4; dy <= 4; ++dy) {
      for (int dx = -4; dx <= 4; ++dx) {
        const int x = sx + dx, y = sy + dy;
        if (x < 0 || y < 0 || x >= nx || y >= ny || cell_state(x, y) != 1) continue;
        const Pose2D c = centre(x, y);
        const double d = std::hypot(c.x - spawn.x, c.y - spawn.y);
        if (d < best) best = d, bx = x, by = y;
      }
    }
    if (bx < 0) throw std::runtime_error("no free cell around the spawn of world '" + world.name + "'");
    sx = bx;
    sy = by;
  }
  Reach reach;
  std::deque<std::pair<int, int>> queue{{sx, sy}};
  cell_state(sx, sy) = 3;
  const int lattice = std::max(1, static_cast<int>(std::lround(options.pose_step_m / step)));
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    ++reach.reachable_cells;
    if (x % lattice == lattice / 2 && y % lattice == lattice / 2) reach.positions.push_back(centre(x, y));
    constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int ax = x + kDx[k], ay = y + kDy[k];
      if (ax < 0 || ay < 0 || ax >= nx || ay >= ny) continue;
      uint8_t& s = cell_state(ax, ay);
      if (s != 1) continue;
      s = 3;
      queue.emplace_back(ax, ay);
    }
  }
  std::sort(reach.positions.begin(), reach.positions.end(),
            [](const Pose2D& a, const Pose2D& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  return reach;
}

void Validate(double resolution_m, const VisibilityOptions& o) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("resolution_m must be > 0");
  if (!(o.connect_step_m > 0.0)) throw std::invalid_argument("connect_step_m must be > 0");
  if (!(o.pose_step_m > 0.0)) throw std::invalid_argument("pose_step_m must be > 0");
  if (o.yaw_steps < 1) throw std::invalid_argument("yaw_steps must be >= 1");
  if (o.image_width_px < 8) throw std::invalid_argument("image_width_px must be >= 8");
  if (!(o.max_range_m >= 0.0)) throw std::invalid_argument("max_range_m must be >= 0");
}

class Digest {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void Value(T v) {
    Bytes(&v, sizeof v);
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 1469598103934665603ull;   // FNV-1a
};

}  // namespace

VisibilityResult ComputeVisibility(const WorldSpec& world, double resolution_m, const VisibilityOptions& options,
                                   const std::function<void(uint64_t, uint64_t)>& progress) {
  Validate(resolution_m, options);
  const std::vector<ObjectSurface> truth = SurfaceVoxels(world, resolution_m, {});
  const TruthIndex index(truth);
  const Reach reach = ReachableFloor(world, options);

  // The camera at the oracle's width, same field of view and mount.
  CameraModel model = world.camera;
  model.height_px = std::max(1, static_cast<int>(std::lround(double(options.image_width_px) * model.height_px / model.width_px)));
  model.width_px = options.image_width_px;
  model.depth_noise_stddev_m = 0.0;
  // A hit counts within the planner's ray length; the camera's own depth limits apply too.
  const float range_max = static_cast<float>(options.max_range_m > 0.0 ? options.max_range_m : model.range_max_m);
  const KeyMath keys(resolution_m);

  const Scene scene(world);
  std::vector<Pose2D> poses;
  for (const Pose2D& p : reach.positions) {
    for (int k = 0; k < options.yaw_steps; ++k) poses.push_back({p.x, p.y, WrapAngle(2.0 * kPi * k / options.yaw_steps)});
  }
  int threads = options.threads > 0 ? options.threads : static_cast<int>(ComputeThreads());
  threads = std::max(1, threads);
  std::vector<std::vector<uint8_t>> seen(threads, std::vector<uint8_t>(index.size(), 0));
  std::atomic<uint64_t> next{0}, done{0};
  const auto work = [&](int t) {
    // A camera and an image per thread (a camera renders one image at a time), on one
    // thread each: the poses are what is split between threads.
    const DepthCamera camera(model, 1);
    DepthImage image;
    for (uint64_t i = next++; i < poses.size(); i = next++) {
      // The camera's own render: each tile against the primitives in its pyramid.
      camera.Render(scene, poses[i], nullptr, &image);
      const Eigen::Vector3f origin = camera.CameraPose(poses[i]).translation().cast<float>();
      for (size_t k = 0; k < image.point_ids.size(); ++k) {
        if (!image.point_hit[k]) continue;   // a no-return ray marks nothing
        const Eigen::Vector3f p(image.xyz_W[3 * k], image.xyz_W[3 * k + 1], image.xyz_W[3 * k + 2]);
        if ((p - origin).squaredNorm() > range_max * range_max) continue;
        VoxelKey key;
        if (keys.ToKey(p.x(), p.y(), p.z(), &key)) index.Mark(key.Pack(), &seen[t]);
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  if (progress) {
    // The calling thread reports while the others render, then joins the work.
    std::thread reporter([&] {
      while (done < poses.size()) {
        progress(done, poses.size());
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
      }
    });
    work(0);
    for (std::thread& th : pool) th.join();
    reporter.join();
    progress(poses.size(), poses.size());
  } else {
    work(0);
    for (std::thread& th : pool) th.join();
  }
  for (int t = 1; t < threads; ++t) {
    for (size_t i = 0; i < index.size(); ++i) seen[0][i] |= seen[t][i];
  }

  VisibilityResult result;
  result.world = world.name;
  result.resolution_m = resolution_m;
  result.reachable_cells = reach.reachable_cells;
  result.poses = poses.size();
  for (size_t o = 0; o < truth.size(); ++o) {
    ObjectVisibility v;
    v.instance_id = truth[o].instance_id;
    v.truth_voxels = truth[o].keys.size();
    for (size_t k = 0; k < truth[o].keys.size(); ++k) {
      if (seen[0][index.object_begin(o) + k]) v.visible.push_back(truth[o].keys[k]);
    }
    result.objects.push_back(std::move(v));
  }
  return result;
}

uint64_t VisibilityFingerprint(const WorldSpec& world, double resolution_m, const VisibilityOptions& options) {
  Digest d;
  d.Bytes(kMagic, sizeof kMagic);
  d.Value(resolution_m);
  for (const ScenePrimitive& p : WorldPrimitives(world)) {
    d.Value(static_cast<int>(p.kind));
    d.Value(p.instance_id);
    d.Bytes(p.a.data(), 3 * sizeof(float));
    d.Bytes(p.b.data(), 3 * sizeof(float));
    d.Bytes(p.c.data(), 3 * sizeof(float));
    d.Value(p.cos_yaw);
    d.Value(p.sin_yaw);
  }
  for (const double v : {world.spawn.x, world.spawn.y, world.spawn.yaw, world.camera.fov_h_rad, world.camera.range_min_m,
                         world.camera.range_max_m, world.camera.height_m, world.camera.pitch_rad,
                         world.robot.footprint.radius_m, world.robot.footprint.length_m, world.robot.footprint.width_m,
                         world.robot.height_m, options.connect_step_m, options.pose_step_m, options.max_range_m}) {
    d.Value(v);
  }
  for (const int v : {world.camera.width_px, world.camera.height_px, static_cast<int>(world.robot.footprint.shape),
                      options.yaw_steps, options.image_width_px}) {
    d.Value(v);
  }
  return d.value();
}

std::string SerializeVisibility(const VisibilityResult& r, uint64_t fingerprint) {
  std::ostringstream out;
  out.precision(17);
  out << kMagic << "\nworld " << r.world << "\nfingerprint " << std::hex << fingerprint << std::dec << "\nresolution "
      << r.resolution_m << "\nreachable_cells " << r.reachable_cells << "\nposes "
      << r.poses << "\nobjects " << r.objects.size() << "\n";
  for (const ObjectVisibility& o : r.objects) {
    out << o.instance_id << ' ' << o.truth_voxels << ' ' << o.visible.size();
    for (const VoxelKey& k : o.visible) out << ' ' << k.x << ' ' << k.y << ' ' << k.z;
    out << '\n';
  }
  return out.str();
}

bool ParseVisibility(const std::string& text, uint64_t expected_fingerprint, VisibilityResult* result, std::string* error) {
  std::istringstream in(text);
  std::string line, word;
  const auto fail = [&](const std::string& what) {
    *error = what;
    return false;
  };
  if (!std::getline(in, line) || line != kMagic) return fail("not a visibility file (first line is not '" + std::string(kMagic) + "')");
  VisibilityResult r;
  uint64_t fingerprint = 0, count = 0;
  if (!(in >> word) || word != "world" || !(in >> r.world)) return fail("missing 'world'");
  if (!(in >> word) || word != "fingerprint" || !(in >> std::hex >> fingerprint >> std::dec)) return fail("missing 'fingerprint'");
  if (fingerprint != expected_fingerprint) return fail("fingerprint differs: the world, camera, robot or options changed");
  if (!(in >> word) || word != "resolution" || !(in >> r.resolution_m) || !(r.resolution_m > 0)) return fail("missing 'resolution'");
  if (!(in >> word) || word != "reachable_cells" || !(in >> r.reachable_cells)) return fail("missing 'reachable_cells'");
  if (!(in >> word) || word != "poses" || !(in >> r.poses)) return fail("missing 'poses'");
  if (!(in >> word) || word != "objects" || !(in >> count) || count > 100000) return fail("missing 'objects'");
  for (uint64_t i = 0; i < count; ++i) {
    ObjectVisibility o;
    uint64_t visible = 0;
    if (!(in >> o.instance_id >> o.truth_voxels >> visible) || visible > o.truth_voxels || o.truth_voxels > (1u << 26)) {
      return fail("object line " + std::to_string(i + 1) + " is malformed");
    }
    if (visible > text.size() / 6) return fail("object line " + std::to_string(i + 1) + " claims more keys than the file holds");
    o.visible.resize(visible);
    for (VoxelKey& k : o.visible) {
      unsigned x = 0, y = 0, z = 0;
      if (!(in >> x >> y >> z) || x > 65535 || y > 65535 || z > 65535) return fail("object " + std::to_string(o.instance_id) + ": bad key");
      k = {static_cast<uint16_t>(x), static_cast<uint16_t>(y), static_cast<uint16_t>(z)};
    }
    r.objects.push_back(std::move(o));
  }
  if (in >> word) return fail("trailing data after the last object");
  *result = std::move(r);
  return true;
}

}  // namespace save::sim
