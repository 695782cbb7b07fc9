#include "sim/sensors/depth_camera.h"

#include "common/camera_pose.h"
#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace save::sim {

DepthCamera::DepthCamera(const CameraModel& model, int threads) : model_(model) {
  threads_ = threads > 0 ? threads : static_cast<int>(ComputeThreads());
  const double f = model.FocalPx();
  const double cx = 0.5 * model.width_px, cy = 0.5 * model.height_px;
  directions_C_.reserve(static_cast<size_t>(model.width_px) * model.height_px);
  t_max_C_.reserve(directions_C_.capacity());
  for (int v = 0; v < model.height_px; ++v) {
    for (int u = 0; u < model.width_px; ++u) {
      directions_C_.push_back(Eigen::Vector3d(f, cx - u - 0.5, cy - v - 0.5).normalized().cast<float>());
      // x: the ray's component along the optical axis.
      t_max_C_.push_back(static_cast<float>(model.range_max_m) / directions_C_.back().x());
    }
  }
}

Eigen::Isometry3d DepthCamera::CameraPose(const Pose2D& base) const {
  return CameraPoseW(base, model_.height_m, model_.pitch_rad);
}

DepthImage DepthCamera::Render(const RayCaster& caster, const Pose2D& base, std::mt19937_64* rng) const {
  DepthImage image;
  Render(caster, base, rng, &image);
  return image;
}

void DepthCamera::Render(const RayCaster& caster, const Pose2D& base, std::mt19937_64* rng, DepthImage* out) const {
  const Eigen::Isometry3d X_WC = CameraPose(base);
  const Eigen::Matrix3f R_WC = X_WC.linear().cast<float>();
  const Eigen::Vector3f origin = X_WC.translation().cast<float>();
  const float range_min = static_cast<float>(model_.range_min_m);
  const float range_max = static_cast<float>(model_.range_max_m);
  const bool noisy = model_.depth_noise_stddev_m > 0.0 && rng != nullptr;
  // One draw from the caller's generator per capture; each row then has its own stream,
  // so the noise does not depend on how the rows are split between threads.
  const uint64_t noise_seed = noisy ? (*rng)() : 0;

  DepthImage& image = *out;
  image.width = model_.width_px;
  image.height = model_.height_px;
  const size_t n = directions_C_.size();
  image.depth_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  image.instance_ids.assign(n, 0);
  // Each pixel first writes its point into its own slot (kind: 0 none, 1 hit, 2 no
  // return); the slots are then packed in pixel order.
  image.xyz_W.resize(3 * n);
  image.point_ids.resize(n);
  image.point_hit.resize(n);
  std::vector<uint8_t>& kind = pixel_kind_scratch_;
  kind.assign(n, 0);

  // Against a Scene, each tile of tile_px x tile_px pixels casts against only what its own
  // pyramid holds: the same hits, a few boxes instead of the room's hierarchy.
  std::optional<Scene> visible;
  const auto* scene = dynamic_cast<const Scene*>(&caster);
  const double f = model_.FocalPx();
  const double cx = 0.5 * model_.width_px, cy = 0.5 * model_.height_px;
  // A large scene's tiles are pruned from its own hierarchy (Scene::Visible): a view's
  // worth of it first would cost as much as the tiles.
  if (scene && !scene->PrunesInVisible()) {
    visible = scene->Visible(X_WC, static_cast<float>(cx / f), static_cast<float>(cy / f), range_max);
  }
  const Scene* tiles_of = visible ? &*visible : scene;
  const int tile_px = scene && scene->PrunesInVisible() ? kPrunedTilePx : kTilePx;
  const int tile_w = tiles_of ? tile_px : model_.width_px;
  const int tile_h = tiles_of ? tile_px : 1;
  // One stretch of a row: its rays are cast together (against the tile's Scene in one
  // call), then turned into depths and points.
  struct RowScratch {
    std::vector<Eigen::Vector3f> d_W;
    std::vector<RayHit> hits;
  };
  // row_rng and noise: the row's noise stream, null when the capture has no noise.
  const auto render_pixels = [&](const Scene* tile, int v, int u_begin, int u_end, std::mt19937_64* row_rng,
                                 std::normal_distribution<float>* noise, RowScratch& rays) {
    const size_t first = static_cast<size_t>(v) * model_.width_px + u_begin;
    const size_t count = static_cast<size_t>(u_end - u_begin);
    rays.d_W.resize(count);
    rays.hits.resize(count);
    for (size_t k = 0; k < count; ++k) rays.d_W[k] = R_WC * directions_C_[first + k];
    const float* const t_max = t_max_C_.data() + first;   // the camera's own, per pixel
    if (tile != nullptr) {
      tile->Cast(origin, rays.d_W.data(), t_max, rays.hits.data(), count);
    } else {
      for (size_t k = 0; k < count; ++k) rays.hits[k] = caster.Cast(origin, rays.d_W[k], t_max[k]);
    }
    // The image's arrays through pointers of this loop's own: a store to `kind` (bytes,
    // which may alias anything) would otherwise make the compiler reload every vector's
    // data pointer for the next pixel.
    float* const depth_m = image.depth_m.data();
    uint32_t* const instance_ids = image.instance_ids.data();
    float* const xyz_W = image.xyz_W.data();
    uint32_t* const point_ids = image.point_ids.data();
    uint8_t* const kinds = kind.data();
    const Eigen::Vector3f* const d_Ws = rays.d_W.data();
    const RayHit* const hits = rays.hits.data();
    for (size_t k = 0; k < count; ++k) {
      const size_t i = first + k;
      const Eigen::Vector3f& d_W = d_Ws[k];
      const float cos_axis = directions_C_[i].x();
      const RayHit& hit = hits[k];
      Eigen::Vector3f p;
      if (!hit.hit) {
        p = origin + (2.0f * range_max) * d_W;
        kinds[i] = 2;
      } else {
        float depth = hit.t * cos_axis;
        if (depth < range_min) continue;
        depth_m[i] = depth;
        instance_ids[i] = hit.instance_id;
        if (noisy) depth = std::max(range_min, depth + (*noise)(*row_rng));
        p = origin + (depth / cos_axis) * d_W;
        kinds[i] = 1;
      }
      xyz_W[3 * i] = p.x();
      xyz_W[3 * i + 1] = p.y();
      xyz_W[3 * i + 2] = p.z();
      point_ids[i] = hit.instance_id;
    }
  };
  // A band of tile rows; each image row keeps its own noise stream across the tiles, so the
  // noise does not depend on the tiling or on how the bands are split between threads. A
  // capture without noise seeds none (seeding a generator writes 312 words).
  const auto render_bands = [&](int band_begin, int band_end, RowScratch& rays, Scene& tile) {
    for (int band = band_begin; band < band_end; ++band) {
      const int v_begin = band * tile_h, v_end = std::min(model_.height_px, v_begin + tile_h);
      std::vector<std::mt19937_64> rngs;
      std::vector<std::normal_distribution<float>> noises;
      if (noisy) {
        rngs.reserve(static_cast<size_t>(v_end - v_begin));
        noises.reserve(static_cast<size_t>(v_end - v_begin));
        for (int v = v_begin; v < v_end; ++v) {
          rngs.emplace_back(noise_seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(v + 1));
          noises.emplace_back(0.0f, static_cast<float>(model_.depth_noise_stddev_m));
        }
      }
      for (int u_begin = 0; u_begin < model_.width_px; u_begin += tile_w) {
        const int u_end = std::min(model_.width_px, u_begin + tile_w);
        if (tiles_of) {
          // Pixel (u, v) looks along (f, cx - u - 0.5, cy - v - 0.5): the tile's rays span
          // these slopes (widened by a little for the rounding of the unit directions).
          constexpr float kSlack = 1e-5f;
          const Scene::Pyramid pyramid{static_cast<float>((cx - u_end + 0.5) / f) - kSlack,
                                       static_cast<float>((cx - u_begin - 0.5) / f) + kSlack,
                                       static_cast<float>((cy - v_end + 0.5) / f) - kSlack,
                                       static_cast<float>((cy - v_begin - 0.5) / f) + kSlack, range_max};
          tiles_of->Visible(X_WC, pyramid, &tile);
        }
        const Scene* target = tiles_of ? &tile : nullptr;
        for (int v = v_begin; v < v_end; ++v) {
          const size_t row = static_cast<size_t>(v - v_begin);
          render_pixels(target, v, u_begin, u_end, noisy ? &rngs[row] : nullptr, noisy ? &noises[row] : nullptr, rays);
        }
      }
    }
  };
  const int bands = (model_.height_px + tile_h - 1) / tile_h;
  const int threads = caster.thread_safe() ? std::min(threads_, bands) : 1;
  // Bands are taken one at a time as threads come free: the sky above the walls costs a
  // fraction of the furniture below, so halves of the image would not balance.
  std::atomic<int> next_band{0};
  const auto take_bands = [&] {
    RowScratch rays;
    Scene tile;   // each tile's scene in turn, in the storage of the one before
    for (int band; (band = next_band.fetch_add(1)) < bands;) render_bands(band, band + 1, rays, tile);
  };
  // One take_bands per thread (a thread that comes late finds the bands taken); what one
  // throws is thrown here once all are done.
  ParallelFor(static_cast<size_t>(threads), [&](size_t) { take_bands(); }, static_cast<unsigned>(threads));

  size_t points = 0;
  image.no_return = 0;
  image.too_near = 0;
  for (size_t i = 0; i < n; ++i) {
    if (kind[i] == 0) {
      ++image.too_near;
      continue;
    }
    image.no_return += kind[i] == 2;
    if (points != i) {
      std::memcpy(&image.xyz_W[3 * points], &image.xyz_W[3 * i], 3 * sizeof(float));
      image.point_ids[points] = image.point_ids[i];
    }
    image.point_hit[points] = kind[i] == 1;
    ++points;
  }
  image.xyz_W.resize(3 * points);   // shrinking keeps the capacity for the next render
  image.point_ids.resize(points);
  image.point_hit.resize(points);
}

}  // namespace save::sim
