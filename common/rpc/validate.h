// Request validation shared by every handler of both services.
//
// Each check returns OK or a status whose code follows the API's contract (INVALID_ARGUMENT
// for malformed values, NOT_FOUND, RESOURCE_EXHAUSTED, FAILED_PRECONDITION for state) and
// whose message names the offending field by its path in the request, e.g.
//   field 'robot_pose.yaw': must be finite (got nan)
// Handlers run all their checks before touching any state, so a rejected request changes
// nothing. The Resolve* functions also turn a save.v1 model message into the plain core
// struct: `*out` holds the base values (the defaults, or a world's own models), each field
// the message sets (non-zero) replaces its base value, and `*out` changes only on success.
#pragma once

#include <string>
#include <string_view>

#include <grpcpp/support/status.h>

#include "common/field_error.h"
#include "common/robot_models.h"
#include "save/v1/common.pb.h"

namespace save::rpc {

#define SAVE_RETURN_IF_ERROR(expr)              \
  do {                                          \
    const ::grpc::Status save_status_ = (expr); \
    if (!save_status_.ok()) return save_status_; \
  } while (false)

/* A value a client sent, for a message: in single quotes, control characters escaped,
   cut after 64 characters ("..."), so an echo can neither forge log lines nor grow the
   status without bound. */
std::string Quote(std::string_view value);

/* A status naming `field`: "field 'F': PROBLEM". */
grpc::Status FieldError(grpc::StatusCode code, const std::string& field, const std::string& problem);
grpc::Status InvalidField(const std::string& field, const std::string& problem);
/* A request's "0 = the default" field: a non-zero `value` replaces `*out`. The core then
   checks the value in force against its rules. */
template <class T, class V>
void SetIfGiven(V value, T* out) {
  if (value != 0) *out = static_cast<T>(value);
}

/* The core's refusal (common/field_error.h) as a status: INVALID_ARGUMENT, or
   RESOURCE_EXHAUSTED for kTooMuchWork. */
grpc::Status ToStatus(const ::save::FieldError& error);

grpc::Status CheckFinite(const std::string& field, double value);
/* Finite and in [lo, hi]. */
grpc::Status CheckInRange(const std::string& field, double value, double lo, double hi);
grpc::Status CheckVec3(const std::string& field, const v1::Vec3& v);
/* Finite with |q| within 1e-3 of 1. */
grpc::Status CheckQuaternion(const std::string& field, const v1::Quaternion& q);
/* Finite position, and a unit orientation when one is given. `required` rejects an
   absent pose (has_field false is passed as `present`). */
grpc::Status CheckPose(const std::string& field, bool present, const v1::Pose& pose, bool required);
grpc::Status CheckPose2D(const std::string& field, bool present, const v1::Pose2D& pose, bool required);
/* `is_valid` is the generated <Enum>_IsValid; `required` also rejects the 0 value. */
grpc::Status CheckEnum(const std::string& field, int value, bool (*is_valid)(int), bool required);
/* 1-64 characters of [A-Za-z0-9_.-]; empty only when allow_empty. */
grpc::Status CheckIdentifier(const std::string& field, const std::string& id, bool allow_empty);
/* Byte payloads: RESOURCE_EXHAUSTED over max_bytes. */
grpc::Status CheckPayloadSize(const std::string& field, size_t bytes, size_t max_bytes);

grpc::Status ResolveCamera(const std::string& field, const v1::CameraModel& in, CameraModel* out);
grpc::Status ResolveLaser(const std::string& field, const v1::LaserModel& in, LaserModel* out);
grpc::Status ResolveRobot(const std::string& field, const v1::RobotModel& in, RobotModel* out);

void ToProto(const CameraModel& in, v1::CameraModel* out);
void ToProto(const LaserModel& in, v1::LaserModel* out);
void ToProto(const RobotModel& in, v1::RobotModel* out);

}  // namespace save::rpc
