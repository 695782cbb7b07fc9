// Frontier goal choice and blacklisting on a hand-made map: a seen 2 m x 2 m floor whose
// border is the one frontier cluster; OMPL's paths on that floor.
#include "server/explore/frontier_goals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/nbv/next_best_view.h"

namespace save::planner {
namespace {

constexpr uint16_t k0 = 32768;

class FrontierGoalsTest : public testing::Test {
 protected:
  FrontierGoalsTest() : map_(0.05, SensorModel{}, NavGridConfig{}) {
    for (int x = 0; x < 40; ++x) {
      for (int y = 0; y < 40; ++y) map_.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);
    }
    map_.FinishRestore(0);
  }
  FrontierChoice Choose(const ExplorationState& state, const FrontierParams& params = {}) {
    GoalReacher reacher(map_, RobotModel{}, robot_, false);
    return ChooseFrontierGoal(map_, &reacher, robot_, state, params,
                              std::chrono::steady_clock::now() + std::chrono::seconds(5), [] { return false; });
  }

  SemanticMap map_;
  const Pose2D robot_{1.0, 1.0, 0.0};   // the patch's centre
};

TEST_F(FrontierGoalsTest, TheBorderIsReachedAndLookedAroundFrom) {
  const FrontierChoice c = Choose({});
  ASSERT_TRUE(c.found) << c.detail;
  EXPECT_EQ(c.clusters, 1u);
  EXPECT_EQ(c.cluster_cells, 4u * 40 - 4);   // the border of a 40 x 40 patch
  EXPECT_NEAR(c.centroid.x(), 1.0, 1e-9);
  EXPECT_NEAR(c.centroid.y(), 1.0, 1e-9);
  // The goal is a border cell (0.025 or 1.975 on one axis), facing away from the robot.
  const double edge = std::max(std::abs(c.goal.x - 1.0), std::abs(c.goal.y - 1.0));
  EXPECT_NEAR(edge, 0.975, 1e-9);
  EXPECT_NEAR(c.goal.yaw, std::atan2(c.goal.y - 1.0, c.goal.x - 1.0), 1e-9);
  // The path ends at the goal, then turns four times 1.44 rad in place.
  ASSERT_GE(c.path.size(), 2u + 4u);
  const Pose2D& arrival = c.path[c.path.size() - 5];
  EXPECT_NEAR(arrival.x, c.goal.x, 1e-9);
  EXPECT_NEAR(arrival.y, c.goal.y, 1e-9);
  for (int t = 1; t <= 4; ++t) {
    const Pose2D& turn = c.path[c.path.size() - 5 + t];
    EXPECT_EQ(turn.x, c.goal.x);
    EXPECT_EQ(turn.y, c.goal.y);
    EXPECT_NEAR(turn.yaw, c.goal.yaw + t * 1.44, 1e-9);
  }
  FrontierParams two_turns;
  two_turns.look_around_turns = 2;
  two_turns.look_around_turn_rad = 3.0;
  const FrontierChoice c2 = Choose({}, two_turns);
  ASSERT_TRUE(c2.found);
  EXPECT_NEAR(c2.path.back().yaw, c2.goal.yaw + 6.0, 1e-9);
}

TEST_F(FrontierGoalsTest, AFailedFrontierIsWrittenOffAndAReachedOneAfterTwoArrivals) {
  ExplorationState state;
  FrontierChoice c = Choose(state);
  ASSERT_TRUE(c.found);
  // ReportOutcome's bookkeeping: a reached goal counts once against its frontier.
  DecisionRecord d;
  d.frontier = true;
  d.frontier_x = c.centroid.x() + 0.3;   // the same frontier: within 0.5 m
  d.frontier_y = c.centroid.y();
  state.decisions[7] = d;
  ASSERT_TRUE(RecordOutcome(&state, 7, true));
  ASSERT_EQ(state.frontiers.size(), 1u);
  EXPECT_EQ(state.frontiers[0].reached, 1);
  EXPECT_FALSE(FrontierBlacklisted(state, 1.0, 1.0, {}));
  EXPECT_TRUE(Choose(state).found);   // one arrival: still worth a goal
  state.decisions[8] = d;
  ASSERT_TRUE(RecordOutcome(&state, 8, true));
  ASSERT_EQ(state.frontiers.size(), 1u);
  EXPECT_EQ(state.frontiers[0].reached, 2);
  c = Choose(state);
  EXPECT_FALSE(c.found);   // reached twice and still there: written off
  EXPECT_EQ(c.blacklisted, 1u);
  EXPECT_NE(c.detail.find("1 blacklisted"), std::string::npos) << c.detail;
  FrontierParams patient;
  patient.max_reached = 3;
  EXPECT_TRUE(Choose(state, patient).found);
  // A failure writes it off at once, whatever max_reached says.
  state.decisions[9] = d;
  ASSERT_TRUE(RecordOutcome(&state, 9, false));
  EXPECT_EQ(state.frontiers[0].failures, 1);
  EXPECT_FALSE(Choose(state, patient).found);
  EXPECT_FALSE(RecordOutcome(&state, 9, false));   // each decision once
  // A frontier 0.6 m away is another one.
  EXPECT_FALSE(FrontierBlacklisted(state, 1.9, 1.0, patient));
}

/* A robot's yaw adds up its turns and a view along -x faces exactly pi; OMPL wants yaws in
   [-pi, pi). Out of bounds, it took the start for invalid and every path was the grid's. */
TEST_F(FrontierGoalsTest, OmplPlansFromAYawOfManyTurnsToAGoalFacingPi) {
  const Pose2D start{0.5, 0.5, 15.707963}, goal{1.5, 1.5, 3.14159265358979323846};
  GoalReacher reacher(map_, RobotModel{}, start, false);
  std::string detail;
  ASSERT_EQ(reacher.Check(goal, {}, &detail), Reach::kUnchecked) << detail;
  const PlannedPath path = reacher.Plan(goal, std::chrono::steady_clock::now() + std::chrono::seconds(5), [] { return false; });
  ASSERT_TRUE(path.found) << path.detail;
  EXPECT_EQ(path.detail.find("grid path"), std::string::npos) << path.detail;   // OMPL's own
  ASSERT_GE(path.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(path.waypoints.front().yaw, start.yaw);   // the caller's poses, as given
  EXPECT_DOUBLE_EQ(path.waypoints.back().yaw, goal.yaw);
}

TEST_F(FrontierGoalsTest, ViewpointsNearerThanTheMinimumDistanceAreSkipped) {
  FrontierParams far;
  far.min_distance_m = 1.5;   // the ten cells nearest the centroid are all 0.975 m away
  const FrontierChoice c = Choose({}, far);
  EXPECT_FALSE(c.found);
  EXPECT_NE(c.detail.find("1 without a reachable viewpoint (0 of them where no robot fits), 0 without a path"),
            std::string::npos)
      << c.detail;
  EXPECT_EQ(c.unreachable_by_construction, 0u);   // too near is no verdict on the frontier
}

TEST_F(FrontierGoalsTest, ARunOutDeadlineEndsTheChoiceAsTimedOut) {
  GoalReacher reacher(map_, RobotModel{}, robot_, false);
  const FrontierChoice c =
      ChooseFrontierGoal(map_, &reacher, robot_, {}, {}, std::chrono::steady_clock::now(), [] { return false; });
  EXPECT_FALSE(c.found);
  EXPECT_TRUE(c.timed_out);
  GoalReacher again(map_, RobotModel{}, robot_, false);
  const FrontierChoice cancelled = ChooseFrontierGoal(
      map_, &again, robot_, {}, {}, std::chrono::steady_clock::now() + std::chrono::seconds(5), [] { return true; });
  EXPECT_TRUE(cancelled.timed_out);
}

/* A corridor 4 m long and 1.5 m wide, walled along its sides: its two open ends are the
   frontiers. The robot stands 1 m from the west end, facing east. */
TEST(FrontierScoreTest, TheOriginalScoreFavoursTheFrontierBehindUnlessHeadingIsOff) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  for (int x = 0; x < 80; ++x) {
    for (int y = 0; y < 30; ++y) map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);
    for (const int y : {-1, 30}) {
      for (uint16_t z = k0 + 2; z < k0 + 6; ++z) map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), z}, 2.0f);
    }
  }
  map.FinishRestore(0);
  const Pose2D robot{1.0, 0.75, 0.0};
  const auto choose = [&](const FrontierParams& params) {
    GoalReacher reacher(map, RobotModel{}, robot, false);
    return ChooseFrontierGoal(map, &reacher, robot, {}, params, std::chrono::steady_clock::now() + std::chrono::seconds(5),
                              [] { return false; });
  };
  // West end: d = 0.975, h = pi, 1/cos floored at 1/0.1: score 9.75 c. East end: d = 2.975,
  // h = 0: score 2.975 c. The clearance c is the same at both ends. The original explorer
  // ranks the highest first, so the robot turns round.
  FrontierChoice c = choose({});
  ASSERT_TRUE(c.found) << c.detail;
  EXPECT_EQ(c.clusters, 2u);
  EXPECT_NEAR(c.goal.x, 0.025, 1e-9);
  // Heading switched off (weight 1e-6): distance decides, 2.975 > 0.975.
  FrontierParams no_heading;
  no_heading.weight_heading = 1e-6;
  c = choose(no_heading);
  ASSERT_TRUE(c.found) << c.detail;
  EXPECT_NEAR(c.goal.x, 3.975, 1e-9);
  EXPECT_NEAR(c.goal.yaw, std::atan2(c.goal.y - 0.75, 3.975 - 1.0), 1e-9);
}

/* The three DONE reasons of NextBestView, each on a map that calls for it. */
TEST_F(FrontierGoalsTest, EveryDoneReasonHasItsCase) {
  const SessionConfig config;
  const Ontology ontology;
  NbvRequest request;
  request.robot = robot_;
  request.strategy = FindStrategy("s-ave");
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  request.cancelled = [] { return false; };
  ExplorationState state;
  SessionCounters counters;

  // The patch's border is a frontier: a goal, not DONE, for either strategy.
  NbvDecision d = DecideNextBestView(map_, config, counters, ontology, &state, request);
  EXPECT_FALSE(d.done) << d.done_detail;
  EXPECT_TRUE(d.frontier_goal);
  EXPECT_EQ(d.target_id, 0u);
  request.strategy = FindStrategy("frontier");
  d = DecideNextBestView(map_, config, counters, ontology, &state, request);
  EXPECT_TRUE(d.frontier_goal);

  // No viewpoint far enough: frontiers remain, none reachable.
  request.frontier.min_distance_m = 1.5;
  d = DecideNextBestView(map_, config, counters, ontology, &state, request);
  EXPECT_TRUE(d.done);
  EXPECT_EQ(d.done_reason, DoneReason::kNoReachableFrontier);
  EXPECT_NE(d.done_detail.find("1 frontier cluster(s)"), std::string::npos) << d.done_detail;
  ASSERT_EQ(d.frontiers_left.size(), 1u);   // the border, near the robot, not beyond its reach
  EXPECT_EQ(d.frontiers_left[0].why, FrontierLeft::Why::kNoViewpoint);
  EXPECT_EQ(d.frontiers_left[0].cells, 156u);

  // Clusters of at least 200 cells only: the 156-cell border is none, nothing is left.
  request.frontier = {};
  request.frontier.min_cluster_cells = 200;
  request.strategy = FindStrategy("s-ave");
  d = DecideNextBestView(map_, config, counters, ontology, &state, request);
  EXPECT_TRUE(d.done);
  EXPECT_EQ(d.done_reason, DoneReason::kAllObjectsProcessed);

  // The budget comes first: two reached views of a budget of two.
  request.frontier = {};
  request.budget.max_views = 2;
  counters.views_reached = 2;
  d = DecideNextBestView(map_, config, counters, ontology, &state, request);
  EXPECT_TRUE(d.done);
  EXPECT_EQ(d.done_reason, DoneReason::kBudgetExhausted);
  counters.views_reached = 1;
  EXPECT_FALSE(DecideNextBestView(map_, config, counters, ontology, &state, request).done);
}

/* A walled room whose one frontier lies along a 15 cm sliver of floor leading out of it,
   beside a wall: no robot's centre fits on any of its cells, so with every object
   processed the decision says EXPLORED rather than NO_REACHABLE_FRONTIER. */
TEST(FrontierDoneTest, FrontiersNoRobotFitsOnEndTheEpisodeAsExplored) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  const auto floor = [&](int x, int y) { map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f); };
  const auto wall = [&](int x, int y) { map.RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), uint16_t(k0 + 4)}, 2.0f); };
  for (int x = -1; x <= 40; ++x) {
    for (int y = -1; y <= 40; ++y) {
      floor(x, y);
      const bool gap = x == 40 && y >= 19 && y <= 21;   // the sliver's mouth
      if ((x == -1 || x == 40 || y == -1 || y == 40) && !gap) wall(x, y);
    }
  }
  // The sliver: x 2.0-2.6 m, y 0.95-1.1 m; a wall along its south side (y 0.9 m), unknown
  // floor north of it (y >= 1.1 m) and past its end (x >= 2.6 m).
  for (int x = 41; x < 52; ++x) {
    for (int y = 19; y <= 21; ++y) floor(x, y);
    wall(x, 18);
  }
  map.FinishRestore(0);
  const SessionConfig config;
  const Ontology ontology;
  NbvRequest request;
  request.robot = {1.0, 1.0, 0.0};
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  request.cancelled = [] { return false; };
  ExplorationState state;
  SessionCounters counters;
  for (const char* name : {"s-ave", "frontier"}) {
    request.strategy = FindStrategy(name);
    const NbvDecision d = DecideNextBestView(map, config, counters, ontology, &state, request);
    ASSERT_TRUE(d.done) << name;
    EXPECT_EQ(d.done_reason, DoneReason::kExplored) << name << ": " << d.done_detail;
    EXPECT_NE(d.done_detail.find("1 frontier cluster(s): 0 blacklisted, 1 without a reachable viewpoint (1 of them where "
                                 "no robot fits)"),
              std::string::npos)
        << d.done_detail;
    // The answer lists it, in the sliver (x 2.05-2.6 m, y 0.95-1.1 m).
    ASSERT_EQ(d.frontiers_left.size(), 1u);
    EXPECT_EQ(d.frontiers_left[0].why, FrontierLeft::Why::kNoRobotFits);
    EXPECT_GT(d.frontiers_left[0].centroid.x(), 2.0);
    EXPECT_LT(d.frontiers_left[0].centroid.x(), 2.6);
    EXPECT_GT(d.frontiers_left[0].centroid.y(), 0.95);
    EXPECT_LT(d.frontiers_left[0].centroid.y(), 1.1);
    EXPECT_GE(d.frontiers_left[0].cells, 10u);
  }
  // s-ave-plus looks at frontiers from set back, where the camera sees the floor: from
  // inside the room it can still look down the sliver, so that is its goal.
  request.strategy = FindStrategy("s-ave-plus");
  const NbvDecision d = DecideNextBestView(map, config, counters, ontology, &state, request);
  EXPECT_FALSE(d.done) << d.done_detail;
  EXPECT_TRUE(d.frontier_goal);
  EXPECT_LT(d.goal.x, 2.0 - 0.25);   // in the room, clear of its east wall
}

}  // namespace
}  // namespace save::planner
