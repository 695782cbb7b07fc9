// One capture as the planner integrates it: world-frame points with the instance id of
// the object each belongs to, the sensor pose they were seen from and the sim time.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace save::planner {

struct LabelledCloud {
  std::string frame_id;
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();                 // sensor origin in W
  Eigen::Quaterniond R_WS = Eigen::Quaterniond::Identity();       // sensor orientation in W
  double sim_time_s = 0.0;
  std::vector<float> xyz_W;                  // 3 floats per point
  std::vector<uint32_t> instance_ids;        // 1 per point, 0 = no object
  std::map<uint32_t, std::string> classes;   // class name per instance id

  size_t size() const { return instance_ids.size(); }
};

}  // namespace save::planner
