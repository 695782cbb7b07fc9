// For tests and benchmarks that feed a simulator capture straight into a planner map,
// without the gRPC round trip: the capture as the labelled cloud IntegrateScan would
// assemble from it.
#pragma once

#include "server/core/labelled_cloud.h"
#include "sim_server/simulator.h"

namespace save::testing {

/* The cloud of an image `camera` rendered of `world` from the base at `pose`. */
inline planner::LabelledCloud CloudOfImage(const sim::DepthCamera& camera, const sim::WorldSpec& world,
                                           const Pose2D& pose, const sim::DepthImage& image) {
  planner::LabelledCloud cloud;
  cloud.p_WS = camera.CameraPose(pose).translation();
  cloud.xyz_W = image.xyz_W;
  cloud.instance_ids = image.point_ids;
  for (const auto& o : world.objects) cloud.classes[o.id] = o.class_name;
  return cloud;
}

inline planner::LabelledCloud CloudOfCapture(const sim::Simulator& simulator, const sim::CaptureData& capture) {
  planner::LabelledCloud cloud = CloudOfImage(simulator.camera(), simulator.world(), capture.robot_pose, capture.image);
  cloud.sim_time_s = capture.sim_time_s;
  return cloud;
}

}  // namespace save::testing
