#include "common/rpc/validate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/net_address.h"

namespace save::rpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ValidateTest, FiniteChecksNameTheField) {
  EXPECT_TRUE(CheckFinite("a.b", 1.0).ok());
  const grpc::Status s = CheckFinite("robot_pose.yaw", kNaN);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'robot_pose.yaw': must be finite (got nan)");
  EXPECT_FALSE(CheckFinite("x", std::numeric_limits<double>::infinity()).ok());
}

TEST(ValidateTest, QuaternionMustBeUnit) {
  v1::Quaternion q;
  q.set_w(std::sqrt(0.5));
  q.set_z(std::sqrt(0.5));
  EXPECT_TRUE(CheckQuaternion("q", q).ok());
  q.set_w(1.0);
  const grpc::Status s = CheckQuaternion("sensor_pose.orientation", q);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("sensor_pose.orientation"), std::string::npos);
  v1::Quaternion zero;  // all zero: not a rotation
  EXPECT_FALSE(CheckQuaternion("q", zero).ok());
}

TEST(ValidateTest, PosesRequiredOrOptional) {
  v1::Pose2D pose;
  EXPECT_EQ(CheckPose2D("robot_pose", false, pose, true).error_message(), "field 'robot_pose': is required");
  EXPECT_TRUE(CheckPose2D("robot_pose", false, pose, false).ok());
  pose.set_y(kNaN);
  EXPECT_EQ(CheckPose2D("robot_pose", true, pose, true).error_message(), "field 'robot_pose.y': must be finite (got nan)");
  v1::Pose p3;
  p3.mutable_position()->set_z(kNaN);
  EXPECT_EQ(CheckPose("pose", true, p3, true).error_message(), "field 'pose.position.z': must be finite (got nan)");
}

TEST(ValidateTest, EnumsAndIdentifiers) {
  EXPECT_EQ(CheckEnum("format", 7, v1::ObjectState_IsValid, true).error_message(), "field 'format': unknown enum value 7");
  EXPECT_FALSE(CheckEnum("state", 0, v1::ObjectState_IsValid, true).ok());
  EXPECT_TRUE(CheckEnum("state", 0, v1::ObjectState_IsValid, false).ok());
  EXPECT_TRUE(CheckIdentifier("id", "robot-1.a_b", false).ok());
  EXPECT_FALSE(CheckIdentifier("id", "has space", false).ok());
  EXPECT_FALSE(CheckIdentifier("id", std::string(65, 'a'), false).ok());
  EXPECT_FALSE(CheckIdentifier("id", "", false).ok());
  EXPECT_TRUE(CheckIdentifier("id", "", true).ok());
  EXPECT_EQ(CheckPayloadSize("chunk", 11, 10).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
}

TEST(ValidateTest, CameraDefaultsAndRanges) {
  CameraModel camera;
  ASSERT_TRUE(ResolveCamera("camera", v1::CameraModel(), &camera).ok());
  EXPECT_EQ(camera.width_px, 640);
  EXPECT_EQ(camera.height_px, 480);
  EXPECT_DOUBLE_EQ(camera.fov_h_rad, kPi / 3);
  EXPECT_EQ(camera.range_max_m, 5.0);
  // fx = 320 / tan(30 deg) = 554.256; fov_v = 2 atan(240 / 554.256) = 46.826 deg.
  EXPECT_NEAR(camera.FocalPx(), 554.256, 1e-3);
  EXPECT_NEAR(camera.FovVRad() * 180 / kPi, 46.826, 1e-3);

  v1::CameraModel bad;
  bad.set_range_min_m(6.0);  // above the default max of 5
  EXPECT_EQ(ResolveCamera("camera", bad, &camera).error_message(),
            "field 'camera.range_max_m': must exceed range_min_m (6, got 5)");
  v1::CameraModel negative;
  negative.set_fov_h_rad(-1.0);
  EXPECT_NE(ResolveCamera("camera", negative, &camera).error_message().find("camera.fov_h_rad"), std::string::npos);
  EXPECT_EQ(camera.width_px, 640);  // a failed resolve leaves the output untouched
}

TEST(ValidateTest, RobotFootprintsAndRoundTrip) {
  v1::RobotModel in;
  in.mutable_footprint()->mutable_rectangle()->set_length_m(0.6);
  in.mutable_footprint()->mutable_rectangle()->set_width_m(0.8);
  in.set_max_linear_speed_mps(0.5);
  RobotModel robot;
  ASSERT_TRUE(ResolveRobot("robot", in, &robot).ok());
  EXPECT_EQ(robot.footprint.shape, Footprint::Shape::kRectangle);
  EXPECT_DOUBLE_EQ(robot.footprint.CircumscribedRadiusM(), 0.5);  // half of hypot(0.6, 0.8)
  EXPECT_EQ(robot.max_angular_speed_radps, 2.0);                   // default kept
  v1::RobotModel out;
  ToProto(robot, &out);
  RobotModel again;
  ASSERT_TRUE(ResolveRobot("robot", out, &again).ok());
  EXPECT_EQ(again.footprint.width_m, 0.8);
  EXPECT_EQ(again.max_linear_speed_mps, 0.5);

  v1::RobotModel zero_radius;
  zero_radius.mutable_footprint()->mutable_circle();
  EXPECT_NE(ResolveRobot("robot", zero_radius, &robot).error_message().find("robot.footprint.circle.radius_m"),
            std::string::npos);
}

}  // namespace
}  // namespace save::rpc

namespace save {
namespace {

TEST(NetAddressTest, OnlyLiteralLoopbackAddressesAndLocalhostAreLoopback) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1:50051"));
  EXPECT_TRUE(IsLoopbackAddress("127.1.2.3:0"));
  EXPECT_TRUE(IsLoopbackAddress("localhost:50051"));
  EXPECT_TRUE(IsLoopbackAddress("[::1]:50051"));
  EXPECT_TRUE(IsLoopbackAddress("unix:/tmp/planner.sock"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0:50051"));
  EXPECT_FALSE(IsLoopbackAddress("[::]:50051"));
  EXPECT_FALSE(IsLoopbackAddress("10.0.0.7:50051"));
  EXPECT_FALSE(IsLoopbackAddress("planner.lab:50051"));
  EXPECT_FALSE(IsLoopbackAddress("127.example.com:50051"));   // a name, not an address: it may resolve anywhere
}

}  // namespace
}  // namespace save
