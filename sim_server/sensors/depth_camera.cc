#include "sim_server/sensors/depth_camera.h"

#include <cmath>
#include <limits>

namespace save::sim {

DepthCamera::DepthCamera(const CameraModel& model) : model_(model) {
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
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(base.x, base.y, model_.height_m);
  X_WC.linear() = (Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(model_.pitch_rad, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  return X_WC;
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
  std::normal_distribution<float> noise(0.0f, static_cast<float>(model_.depth_noise_stddev_m));

  DepthImage& image = *out;
  image.width = model_.width_px;
  image.height = model_.height_px;
  image.no_return = 0;
  image.too_near = 0;
  const size_t n = directions_C_.size();
  image.depth_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  image.instance_ids.assign(n, 0);
  image.xyz_W.resize(3 * n);      // at most one point per pixel; trimmed below
  image.point_ids.resize(n);
  float* xyz = image.xyz_W.data();
  uint32_t* ids = image.point_ids.data();
  size_t points = 0;
  const auto emit = [&](const Eigen::Vector3f& p, uint32_t id) {
    xyz[3 * points] = p.x();
    xyz[3 * points + 1] = p.y();
    xyz[3 * points + 2] = p.z();
    ids[points++] = id;
  };
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& d_C = directions_C_[i];
    const Eigen::Vector3f d_W = R_WC * d_C;
    const float cos_axis = d_C.x();              // the ray's component along the optical axis
    const RayHit hit = caster.Cast(origin, d_W, range_max / cos_axis);
    if (!hit.hit) {
      emit(origin + (2.0f * range_max) * d_W, 0);
      ++image.no_return;
      continue;
    }
    float depth = hit.t * cos_axis;
    if (depth < range_min) {
      ++image.too_near;
      continue;
    }
    image.depth_m[i] = depth;
    image.instance_ids[i] = hit.instance_id;
    if (noisy) depth = std::max(range_min, depth + noise(*rng));
    emit(origin + (depth / cos_axis) * d_W, hit.instance_id);
  }
  image.xyz_W.resize(3 * points);   // shrinking keeps the capacity for the next render
  image.point_ids.resize(points);
}

}  // namespace save::sim
