#include "sim_server/sensors/depth_camera.h"

#include "common/camera_pose.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <thread>

namespace save::sim {

DepthCamera::DepthCamera(const CameraModel& model, int threads) : model_(model) {
  threads_ = threads > 0 ? threads : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 2u));
  const double f = model.FocalPx();
  const double cx = 0.5 * model.width_px, cy = 0.5 * model.height_px;
  directions_C_.reserve(static_cast<size_t>(model.width_px) * model.height_px);
  for (int v = 0; v < model.height_px; ++v) {
    for (int u = 0; u < model.width_px; ++u) {
      directions_C_.push_back(Eigen::Vector3d(f, cx - u - 0.5, cy - v - 0.5).normalized().cast<float>());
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
  std::vector<uint8_t>& kind = pixel_kind_scratch_;
  kind.assign(n, 0);

  // Against a Scene, only what the camera's pyramid holds: the same hits, fewer boxes.
  std::optional<Scene> visible;
  if (const auto* scene = dynamic_cast<const Scene*>(&caster)) {
    const float f = static_cast<float>(model_.FocalPx());
    visible = scene->Visible(X_WC, 0.5f * model_.width_px / f, 0.5f * model_.height_px / f, range_max);
  }
  const RayCaster& target = visible ? static_cast<const RayCaster&>(*visible) : caster;
  const auto render_rows = [&](int row_begin, int row_end) {
    std::normal_distribution<float> noise(0.0f, static_cast<float>(model_.depth_noise_stddev_m));
    for (int v = row_begin; v < row_end; ++v) {
      std::mt19937_64 row_rng(noise_seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(v + 1));
      for (size_t i = static_cast<size_t>(v) * model_.width_px; i < static_cast<size_t>(v + 1) * model_.width_px; ++i) {
        const Eigen::Vector3f& d_C = directions_C_[i];
        const Eigen::Vector3f d_W = R_WC * d_C;
        const float cos_axis = d_C.x();   // the ray's component along the optical axis
        const RayHit hit = target.Cast(origin, d_W, range_max / cos_axis);
        Eigen::Vector3f p;
        if (!hit.hit) {
          p = origin + (2.0f * range_max) * d_W;
          kind[i] = 2;
        } else {
          float depth = hit.t * cos_axis;
          if (depth < range_min) continue;
          image.depth_m[i] = depth;
          image.instance_ids[i] = hit.instance_id;
          if (noisy) depth = std::max(range_min, depth + noise(row_rng));
          p = origin + (depth / cos_axis) * d_W;
          kind[i] = 1;
        }
        image.xyz_W[3 * i] = p.x();
        image.xyz_W[3 * i + 1] = p.y();
        image.xyz_W[3 * i + 2] = p.z();
        image.point_ids[i] = hit.instance_id;
      }
    }
  };
  const int threads = caster.thread_safe() ? std::min(threads_, model_.height_px) : 1;
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) {
    workers.emplace_back(render_rows, model_.height_px * t / threads, model_.height_px * (t + 1) / threads);
  }
  render_rows(0, model_.height_px / threads);
  for (auto& w : workers) w.join();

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
    ++points;
  }
  image.xyz_W.resize(3 * points);   // shrinking keeps the capacity for the next render
  image.point_ids.resize(points);
}

}  // namespace save::sim
