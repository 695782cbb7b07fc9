// For tests and benchmarks that feed a simulator capture straight into a planner map,
// without the gRPC round trip: the capture as the labelled cloud IntegrateScan would
// assemble from it.
#pragma once

#include "server/core/labelled_cloud.h"
#include "sim_server/simulator.h"

namespace save::testing {

inline planner::LabelledCloud CloudOfCapture(const sim::Simulator& simulator, const sim::CaptureData& capture) {
  planner::LabelledCloud cloud;
  cloud.p_WS = simulator.camera().CameraPose(capture.robot_pose).translation();
  cloud.sim_time_s = capture.sim_time_s;
  cloud.xyz_W = capture.image.xyz_W;
  cloud.instance_ids = capture.image.point_ids;
  for (const auto& o : simulator.world().objects) cloud.classes[o.id] = o.class_name;
  return cloud;
}

}  // namespace save::testing
