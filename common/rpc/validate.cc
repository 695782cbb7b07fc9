#include "common/rpc/validate.h"

#include <cmath>
#include <sstream>

#include "common/log.h"

namespace save::rpc {
namespace {

std::string Number(double value) { return NumberText(value); }

/* A "0 = default" model field: 0 keeps `*out`, anything else must lie in [lo, hi]. */
grpc::Status Optional(const std::string& field, double value, double lo, double hi, double* out) {
  if (value == 0.0) return grpc::Status::OK;
  SAVE_RETURN_IF_ERROR(CheckInRange(field, value, lo, hi));
  *out = value;
  return grpc::Status::OK;
}

grpc::Status OptionalCount(const std::string& field, uint32_t value, uint32_t lo, uint32_t hi, int* out) {
  if (value == 0) return grpc::Status::OK;
  if (value < lo || value > hi) {
    return InvalidField(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                   "] or 0 for the default (got " + std::to_string(value) + ")");
  }
  *out = static_cast<int>(value);
  return grpc::Status::OK;
}

}  // namespace

grpc::Status FieldError(grpc::StatusCode code, const std::string& field, const std::string& problem) {
  return grpc::Status(code, "field '" + field + "': " + problem);
}

grpc::Status InvalidField(const std::string& field, const std::string& problem) {
  return FieldError(grpc::StatusCode::INVALID_ARGUMENT, field, problem);
}

grpc::Status ToStatus(const ::save::FieldError& error) {
  const grpc::StatusCode code = error.kind == ::save::FieldError::Kind::kTooMuchWork
                                    ? grpc::StatusCode::RESOURCE_EXHAUSTED
                                    : grpc::StatusCode::INVALID_ARGUMENT;
  return FieldError(code, error.field, error.problem);
}

grpc::Status CheckFinite(const std::string& field, double value) {
  ::save::FieldError error;
  return CheckFiniteValue(field, value, &error) ? grpc::Status::OK : ToStatus(error);
}

grpc::Status CheckInRange(const std::string& field, double value, double lo, double hi) {
  ::save::FieldError error;
  return CheckRange(field, value, lo, hi, &error) ? grpc::Status::OK : ToStatus(error);
}

grpc::Status CheckVec3(const std::string& field, const v1::Vec3& v) {
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".x", v.x()));
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".y", v.y()));
  return CheckFinite(field + ".z", v.z());
}

grpc::Status CheckQuaternion(const std::string& field, const v1::Quaternion& q) {
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".w", q.w()));
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".x", q.x()));
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".y", q.y()));
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".z", q.z()));
  const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (std::abs(norm - 1.0) > 1e-3) {
    return InvalidField(field, "must be a unit quaternion (|q| = " + Number(norm) + ")");
  }
  return grpc::Status::OK;
}

grpc::Status CheckPose(const std::string& field, bool present, const v1::Pose& pose, bool required) {
  if (!present) return required ? InvalidField(field, "is required") : grpc::Status::OK;
  SAVE_RETURN_IF_ERROR(CheckVec3(field + ".position", pose.position()));
  if (pose.has_orientation()) SAVE_RETURN_IF_ERROR(CheckQuaternion(field + ".orientation", pose.orientation()));
  return grpc::Status::OK;
}

grpc::Status CheckPose2D(const std::string& field, bool present, const v1::Pose2D& pose, bool required) {
  if (!present) return required ? InvalidField(field, "is required") : grpc::Status::OK;
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".x", pose.x()));
  SAVE_RETURN_IF_ERROR(CheckFinite(field + ".y", pose.y()));
  return CheckFinite(field + ".yaw", pose.yaw());
}

grpc::Status CheckEnum(const std::string& field, int value, bool (*is_valid)(int), bool required) {
  if (!is_valid(value)) return InvalidField(field, "unknown enum value " + std::to_string(value));
  if (required && value == 0) return InvalidField(field, "is required (got the UNSPECIFIED value)");
  return grpc::Status::OK;
}

std::string Quote(std::string_view value) {
  constexpr size_t kMaxShown = 64;
  std::string shown = EscapeControl(value.substr(0, kMaxShown));
  if (value.size() > kMaxShown) shown += "...";
  return "'" + shown + "'";
}

grpc::Status CheckIdentifier(const std::string& field, const std::string& id, bool allow_empty) {
  if (id.empty()) return allow_empty ? grpc::Status::OK : InvalidField(field, "is required");
  if (id.size() > 64) return InvalidField(field, "must be at most 64 characters (got " + std::to_string(id.size()) + ")");
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return InvalidField(field, "may only hold [A-Za-z0-9_.-] (got " + Quote(id) + ")");
  }
  return grpc::Status::OK;
}

grpc::Status CheckPayloadSize(const std::string& field, size_t bytes, size_t max_bytes) {
  if (bytes <= max_bytes) return grpc::Status::OK;
  return FieldError(grpc::StatusCode::RESOURCE_EXHAUSTED, field,
                    std::to_string(bytes) + " bytes exceed the limit of " + std::to_string(max_bytes));
}

grpc::Status ResolveCamera(const std::string& field, const v1::CameraModel& in, CameraModel* out) {
  CameraModel m = *out;
  SAVE_RETURN_IF_ERROR(OptionalCount(field + ".width_px", in.width_px(), 8, 4096, &m.width_px));
  SAVE_RETURN_IF_ERROR(OptionalCount(field + ".height_px", in.height_px(), 8, 4096, &m.height_px));
  SAVE_RETURN_IF_ERROR(Optional(field + ".fov_h_rad", in.fov_h_rad(), 0.01, 3.0, &m.fov_h_rad));
  SAVE_RETURN_IF_ERROR(Optional(field + ".range_min_m", in.range_min_m(), 0.01, 100.0, &m.range_min_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".range_max_m", in.range_max_m(), 0.01, 100.0, &m.range_max_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".height_m", in.height_m(), 0.01, 5.0, &m.height_m));
  SAVE_RETURN_IF_ERROR(CheckInRange(field + ".pitch_rad", in.pitch_rad(), -kPi / 2, kPi / 2));
  if (in.pitch_rad() != 0.0) m.pitch_rad = in.pitch_rad();
  SAVE_RETURN_IF_ERROR(CheckInRange(field + ".depth_noise_stddev_m", in.depth_noise_stddev_m(), 0.0, 1.0));
  if (in.depth_noise_stddev_m() != 0.0) m.depth_noise_stddev_m = in.depth_noise_stddev_m();
  if (m.range_min_m >= m.range_max_m) {
    return InvalidField(field + ".range_max_m", "must exceed range_min_m (" + Number(m.range_min_m) + ", got " +
                                                    Number(m.range_max_m) + ")");
  }
  *out = m;
  return grpc::Status::OK;
}

grpc::Status ResolveLaser(const std::string& field, const v1::LaserModel& in, LaserModel* out) {
  LaserModel m = *out;
  SAVE_RETURN_IF_ERROR(OptionalCount(field + ".num_beams", in.num_beams(), 1, 8192, &m.num_beams));
  SAVE_RETURN_IF_ERROR(CheckInRange(field + ".angle_min_rad", in.angle_min_rad(), -kPi, kPi));
  SAVE_RETURN_IF_ERROR(CheckInRange(field + ".angle_max_rad", in.angle_max_rad(), -kPi, kPi));
  if (in.angle_min_rad() != 0.0 || in.angle_max_rad() != 0.0) {
    if (in.angle_min_rad() >= in.angle_max_rad()) {
      return InvalidField(field + ".angle_max_rad", "must exceed angle_min_rad");
    }
    m.angle_min_rad = in.angle_min_rad();
    m.angle_max_rad = in.angle_max_rad();
  }
  SAVE_RETURN_IF_ERROR(Optional(field + ".range_min_m", in.range_min_m(), 0.01, 100.0, &m.range_min_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".range_max_m", in.range_max_m(), 0.01, 100.0, &m.range_max_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".height_m", in.height_m(), 0.01, 5.0, &m.height_m));
  if (m.range_min_m >= m.range_max_m) return InvalidField(field + ".range_max_m", "must exceed range_min_m");
  *out = m;
  return grpc::Status::OK;
}

grpc::Status ResolveRobot(const std::string& field, const v1::RobotModel& in, RobotModel* out) {
  RobotModel m = *out;
  if (in.has_footprint()) {
    const v1::Footprint& fp = in.footprint();
    if (fp.has_circle()) {
      SAVE_RETURN_IF_ERROR(CheckInRange(field + ".footprint.circle.radius_m", fp.circle().radius_m(), 0.05, 2.0));
      m.footprint.shape = Footprint::Shape::kCircle;
      m.footprint.radius_m = fp.circle().radius_m();
    } else if (fp.has_rectangle()) {
      SAVE_RETURN_IF_ERROR(CheckInRange(field + ".footprint.rectangle.length_m", fp.rectangle().length_m(), 0.05, 4.0));
      SAVE_RETURN_IF_ERROR(CheckInRange(field + ".footprint.rectangle.width_m", fp.rectangle().width_m(), 0.05, 4.0));
      m.footprint.shape = Footprint::Shape::kRectangle;
      m.footprint.length_m = fp.rectangle().length_m();
      m.footprint.width_m = fp.rectangle().width_m();
    }
  }
  SAVE_RETURN_IF_ERROR(Optional(field + ".height_m", in.height_m(), 0.05, 5.0, &m.height_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".max_linear_speed_mps", in.max_linear_speed_mps(), 1e-3, 10.0, &m.max_linear_speed_mps));
  SAVE_RETURN_IF_ERROR(Optional(field + ".max_angular_speed_radps", in.max_angular_speed_radps(), 1e-3, 20.0, &m.max_angular_speed_radps));
  SAVE_RETURN_IF_ERROR(Optional(field + ".max_linear_accel_mps2", in.max_linear_accel_mps2(), 1e-3, 50.0, &m.max_linear_accel_mps2));
  SAVE_RETURN_IF_ERROR(Optional(field + ".max_angular_accel_radps2", in.max_angular_accel_radps2(), 1e-3, 100.0, &m.max_angular_accel_radps2));
  SAVE_RETURN_IF_ERROR(Optional(field + ".goal_tolerance_xy_m", in.goal_tolerance_xy_m(), 1e-3, 5.0, &m.goal_tolerance_xy_m));
  SAVE_RETURN_IF_ERROR(Optional(field + ".goal_tolerance_yaw_rad", in.goal_tolerance_yaw_rad(), 1e-3, kPi, &m.goal_tolerance_yaw_rad));
  *out = m;
  return grpc::Status::OK;
}

void ToProto(const CameraModel& in, v1::CameraModel* out) {
  out->set_width_px(static_cast<uint32_t>(in.width_px));
  out->set_height_px(static_cast<uint32_t>(in.height_px));
  out->set_fov_h_rad(in.fov_h_rad);
  out->set_range_min_m(in.range_min_m);
  out->set_range_max_m(in.range_max_m);
  out->set_height_m(in.height_m);
  out->set_pitch_rad(in.pitch_rad);
  out->set_depth_noise_stddev_m(in.depth_noise_stddev_m);
}

void ToProto(const LaserModel& in, v1::LaserModel* out) {
  out->set_num_beams(static_cast<uint32_t>(in.num_beams));
  out->set_angle_min_rad(in.angle_min_rad);
  out->set_angle_max_rad(in.angle_max_rad);
  out->set_range_min_m(in.range_min_m);
  out->set_range_max_m(in.range_max_m);
  out->set_height_m(in.height_m);
}

void ToProto(const RobotModel& in, v1::RobotModel* out) {
  if (in.footprint.shape == Footprint::Shape::kCircle) {
    out->mutable_footprint()->mutable_circle()->set_radius_m(in.footprint.radius_m);
  } else {
    out->mutable_footprint()->mutable_rectangle()->set_length_m(in.footprint.length_m);
    out->mutable_footprint()->mutable_rectangle()->set_width_m(in.footprint.width_m);
  }
  out->set_height_m(in.height_m);
  out->set_max_linear_speed_mps(in.max_linear_speed_mps);
  out->set_max_angular_speed_radps(in.max_angular_speed_radps);
  out->set_max_linear_accel_mps2(in.max_linear_accel_mps2);
  out->set_max_angular_accel_radps2(in.max_angular_accel_radps2);
  out->set_goal_tolerance_xy_m(in.goal_tolerance_xy_m);
  out->set_goal_tolerance_yaw_rad(in.goal_tolerance_yaw_rad);
}

}  // namespace save::rpc
