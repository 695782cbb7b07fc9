// For tests and benchmarks that feed a simulator capture straight into a planner map,
// without the gRPC round trip: the capture as the labelled cloud IntegrateScan would
// assemble from it.
#pragma once

#include "server/model/labelled_cloud.h"
#include <string>

#include "sim/simulator.h"
#include "sim/world/world_loader.h"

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

/* The cloud of one capture in the world file `world_file`, after the robot drove from
   the spawn to `pose` (a zero pose: at the spawn). */
inline planner::LabelledCloud CaptureInWorld(const std::string& world_file, const Pose2D& pose) {
  sim::Simulator simulator;
  std::string error;
  if (!simulator.LoadWorld(sim::LoadWorldFile(world_file), &error)) return {};
  sim::PathOptions quiet;
  quiet.capture_rate_hz = 0;
  quiet.pose_rate_hz = 0;
  if (pose.x != 0 || pose.y != 0 || pose.yaw != 0) simulator.ExecutePath({pose}, quiet, [](const sim::MotionEvent&) { return true; });
  return CloudOfCapture(simulator, simulator.Capture(false));
}

}  // namespace save::testing
