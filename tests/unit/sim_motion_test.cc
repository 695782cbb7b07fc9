#include <gtest/gtest.h>

#include "sim/robot/motion.h"
#include "sim/simulator.h"
#include "sim/world/world_loader.h"
#include "sim_test_world.h"

namespace save::sim {
namespace {

TEST(TrapezoidTest, FullSpeedAndTriangleProfiles) {
  // 1 m at 0.12 m/s, 1 m/s^2: ramps of 0.12 s cover 0.0072 m each, the cruise
  // (1 - 0.0144) / 0.12 = 8.21333 s: 8.45333 s in all.
  const TrapezoidProfile straight(1.0, 0.12, 1.0);
  EXPECT_NEAR(straight.duration(), 8.453333, 1e-6);
  EXPECT_NEAR(straight.Position(0.12), 0.0072, 1e-12);
  EXPECT_NEAR(straight.Position(100.0), 1.0, 1e-12);
  // pi/2 rad at 2 rad/s, 2 rad/s^2: full speed would need 2 rad, so a triangle of
  // 2 sqrt((pi/2) / 2) = 1.772454 s.
  const TrapezoidProfile turn(3.14159265358979 / 2, 2.0, 2.0);
  EXPECT_NEAR(turn.duration(), 1.772454, 1e-6);
  EXPECT_NEAR(turn.Position(turn.duration() / 2), 3.14159265358979 / 4, 1e-9);
}

TEST(MotionTest, TurnsTowardsEachWaypointDrivesAndTurnsToTheLastYaw) {
  const RobotModel robot;
  const Motion m = Motion::FollowPath({0, 0, 0}, {{0, 1, 0}}, robot);
  // Turn +pi/2, drive 1 m, turn -pi/2 back to yaw 0.
  EXPECT_NEAR(m.duration(), 2 * 1.772454 + 8.453333, 1e-5);
  EXPECT_NEAR(m.end().x, 0.0, 1e-9);
  EXPECT_NEAR(m.end().y, 1.0, 1e-9);
  EXPECT_NEAR(m.end().yaw, 0.0, 1e-9);
  EXPECT_NEAR(m.At(1.772454).yaw, 3.14159265358979 / 2, 1e-6);
  EXPECT_NEAR(m.TravelledAt(m.duration()), 1.0, 1e-9);
  // An in-place spin: two waypoints at the robot's position.
  const Motion spin = Motion::FollowPath({0, 0, 0}, {{0, 0, 1.4}, {0, 0, 2.8}}, robot);
  EXPECT_NEAR(spin.end().yaw, 2.8, 1e-9);
  EXPECT_NEAR(spin.TravelledAt(spin.duration()), 0.0, 1e-12);
}

TEST(MotionTest, DriveRampsWithinItsDuration) {
  const RobotModel robot;
  // 0.1 m/s for 2 s with 1 m/s^2: 0.1 s ramps, 0.1 * (2 - 0.1) = 0.19 m.
  const Motion m = Motion::Drive({0, 0, 0}, 0.1, 0.0, 2.0, robot);
  EXPECT_NEAR(m.duration(), 2.0, 1e-9);
  EXPECT_NEAR(m.end().x, 0.19, 1e-9);
  // Commands are clipped to the limits: 5 m/s becomes 0.12 m/s.
  const Motion fast = Motion::Drive({0, 0, 0}, 5.0, 0.0, 2.0, robot);
  EXPECT_NEAR(fast.end().x, 0.12 * (2 - 0.12), 1e-9);
  // A quarter turn on the spot: w = 1 rad/s for 2 s with 2 rad/s^2 ramps of 0.5 s: 1.5 rad.
  const Motion turn = Motion::Drive({0, 0, 0}, 0.0, 1.0, 2.0, robot);
  EXPECT_NEAR(turn.end().yaw, 1.5, 1e-9);
}

class SimulatorTest : public ::testing::Test {
 protected:
  SimulatorTest() : dir_("simulator") {
    std::string error;
    EXPECT_TRUE(sim_.LoadWorld(LoadWorldFile(testing::WriteCubeRoom(dir_)), &error)) << error;
  }
  testing::TempWorldDir dir_;
  Simulator sim_;
};

TEST_F(SimulatorTest, StraightLineIsReachedAndTheClockIsSimTime) {
  std::vector<double> capture_times;
  int poses = 0;
  const MotionReport r = sim_.ExecutePath({{1.0, 0.0, 0.0}}, PathOptions{}, [&](const MotionEvent& e) {
    if (e.kind == MotionEvent::Kind::kCapture) capture_times.push_back(e.sim_time_s);
    else ++poses;
    return true;
  });
  EXPECT_EQ(r.end, MotionEnd::kReached) << r.detail;
  EXPECT_NEAR(r.final_pose.x, 1.0, 1e-9);
  EXPECT_NEAR(r.travelled_m, 1.0, 1e-9);
  EXPECT_NEAR(r.sim_time_s, 8.453333, 1e-5);
  // 1 Hz captures at 1, 2, ..., 8 s; 5 Hz poses: 42 in 8.45 s.
  ASSERT_EQ(capture_times.size(), 8u);
  EXPECT_NEAR(capture_times[0], 1.0, Simulator::kStepS);
  EXPECT_EQ(poses, 42);
  EXPECT_NEAR(sim_.sim_time_s(), 8.453333, 1e-5);
}

TEST_F(SimulatorTest, ABlockedPathStopsBeforeTheCollision) {
  const MotionReport r = sim_.ExecutePath({{3.5, 0.0, 0.0}}, PathOptions{0, 0, 0}, [](const MotionEvent&) { return true; });
  EXPECT_EQ(r.end, MotionEnd::kCollision);
  EXPECT_NE(r.detail.find("the_cube"), std::string::npos) << r.detail;
  // The cube's face is at x = 2 and the footprint's radius 0.25 m: the robot stops just
  // short of x = 1.75 (within one 20 ms step at 0.12 m/s, plus Bullet's 5 mm margin).
  EXPECT_LT(r.final_pose.x, 1.751);
  EXPECT_GT(r.final_pose.x, 1.73);
  EXPECT_EQ(sim_.Contact(sim_.pose()), -1);
}

TEST_F(SimulatorTest, TurnInPlaceAndCancellation) {
  const MotionReport turn = sim_.ExecutePath({{0.0, 0.0, 3.0}}, PathOptions{0, 0, 0}, [](const MotionEvent&) { return true; });
  EXPECT_EQ(turn.end, MotionEnd::kReached);
  EXPECT_NEAR(turn.final_pose.yaw, 3.0, 1e-9);
  EXPECT_NEAR(turn.travelled_m, 0.0, 1e-12);
  int events = 0;
  const MotionReport cancelled = sim_.ExecutePath({{1.0, 0.0, 0.0}}, PathOptions{}, [&](const MotionEvent&) {
    return ++events < 3;   // the client goes away at the third event
  });
  EXPECT_EQ(cancelled.end, MotionEnd::kAborted);
  EXPECT_LT(cancelled.final_pose.x, 1.0);
  const MotionReport timeout = sim_.ExecutePath({{-1.0, 0.0, 0.0}}, PathOptions{0, 0, 1.0}, [](const MotionEvent&) { return true; });
  EXPECT_EQ(timeout.end, MotionEnd::kAborted);
  EXPECT_NE(timeout.detail.find("timed out"), std::string::npos);
}

TEST_F(SimulatorTest, DriveAndResetAndSpawnInCollision) {
  const MotionReport r = sim_.Drive(0.1, 0.0, 2.0);
  EXPECT_EQ(r.end, MotionEnd::kReached);
  EXPECT_NEAR(sim_.pose().x, 0.19, 1e-9);
  EXPECT_NEAR(sim_.sim_time_s(), 2.0, 1e-9);
  const MotionReport idle = sim_.Drive(0.0, 0.0, 1.5);
  EXPECT_NEAR(idle.sim_time_s, 3.5, 1e-9);   // standing still still takes sim time
  sim_.Reset();
  EXPECT_EQ(sim_.pose().x, 0.0);
  EXPECT_EQ(sim_.sim_time_s(), 0.0);

  testing::TempWorldDir dir("spawn_blocked");
  testing::WriteCubeRoom(dir);
  const std::string path = dir.Write("blocked.yaml", "name: blocked\nspawn: {x: 2.5, y: 0, yaw: 0}\nobjects:\n"
                                                     "  - {id: 1, name: c, model: cube, pose: [2.5, 0, 0, 0]}\n");
  std::string error;
  EXPECT_FALSE(sim_.LoadWorld(LoadWorldFile(path), &error));
  EXPECT_NE(error.find("in collision with 'c'"), std::string::npos) << error;
  EXPECT_EQ(sim_.world().name, "cube_room");   // the previous world stays
}

}  // namespace
}  // namespace save::sim
