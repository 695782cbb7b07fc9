#include <limits>

#include <gtest/gtest.h>

#include "sim_server/service/simulator_service.h"

namespace save::sim {
namespace {

TEST(SimRequestsTest, ExecutePathNeedsFinitePoses) {
  v1::ExecutePathRequest r;
  EXPECT_EQ(CheckExecutePath(r).error_message(), "field 'path': needs at least one pose");
  r.add_path()->set_x(1.0);
  EXPECT_TRUE(CheckExecutePath(r).ok());
  r.add_path()->set_yaw(std::numeric_limits<double>::infinity());
  EXPECT_EQ(CheckExecutePath(r).error_message(), "field 'path[1].yaw': must be finite (got inf)");
  r.mutable_path(1)->set_yaw(0.0);
  r.set_capture_rate_hz(-1.0);
  EXPECT_NE(CheckExecutePath(r).error_message().find("capture_rate_hz"), std::string::npos);
}

TEST(SimRequestsTest, DriveDurationAndGroundTruthResolution) {
  v1::DriveRequest drive;
  EXPECT_EQ(CheckDrive(drive).error_message(), "field 'duration_s': must be in (0, 10] (got 0.000000)");
  drive.set_duration_s(1.0);
  drive.set_linear_mps(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CheckDrive(drive).error_message(), "field 'linear_mps': must be finite (got nan)");

  v1::GetGroundTruthRequest truth;
  EXPECT_NE(CheckGetGroundTruth(truth).error_message().find("resolution_m"), std::string::npos);
  truth.set_resolution_m(-0.05);
  EXPECT_FALSE(CheckGetGroundTruth(truth).ok());
  truth.set_resolution_m(0.05);
  EXPECT_TRUE(CheckGetGroundTruth(truth).ok());
}

TEST(SimRequestsTest, LoadWorldNeedsAWorldNameAndValidOverrides) {
  v1::LoadWorldRequest r;
  EXPECT_EQ(CheckLoadWorld(r).error_message(), "field 'world': is required");
  r.set_world("prof_office");
  EXPECT_TRUE(CheckLoadWorld(r).ok());
  r.mutable_camera()->set_fov_h_rad(4.0);
  EXPECT_NE(CheckLoadWorld(r).error_message().find("camera.fov_h_rad"), std::string::npos);
}

}  // namespace
}  // namespace save::sim
