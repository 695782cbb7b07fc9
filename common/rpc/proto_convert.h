// Conversions of the geometric values every service sends: Eigen vectors and poses, and
// planar poses, into their save.v1 messages.
#pragma once

#include <Eigen/Geometry>

#include "common/pose2d.h"
#include "save/v1/common.pb.h"

namespace save::rpc {

inline void ToProto(const Eigen::Vector3d& v, v1::Vec3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

inline void ToProto(const Eigen::Isometry3d& X, v1::Pose* out) {
  ToProto(Eigen::Vector3d(X.translation()), out->mutable_position());
  const Eigen::Quaterniond q(X.linear());
  out->mutable_orientation()->set_w(q.w());
  out->mutable_orientation()->set_x(q.x());
  out->mutable_orientation()->set_y(q.y());
  out->mutable_orientation()->set_z(q.z());
}

inline void ToProto(const Pose2D& p, v1::Pose2D* out) {
  out->set_x(p.x);
  out->set_y(p.y);
  out->set_yaw(p.yaw);
}

inline Eigen::Vector3d FromProto(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace save::rpc
