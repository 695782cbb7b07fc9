// NextBestView on maps built from real save-sim captures: the goals it returns are
// reachable and the simulator drives their paths to REACHED; ReportOutcome feeds back;
// bad requests get their codes and change nothing.
#include <cmath>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "two_servers.h"

namespace save {
namespace {

class NbvTest : public testing::TwoServersTest {
 protected:
  void Setup(const std::string& world) {
    LoadWorld(world);
    CreateSession("robot");
    Capture();
    // Look around first, as an episode starts: the camera sees the floor only from 1.4 m
    // on, but what stands around the robot is seen in the turn.
    v1::NextBestViewResponse spin;
    for (const double yaw : {1.57, 3.14, -1.57, 0.0}) {
      v1::Pose2D* p = spin.add_path();
      p->set_yaw(yaw);
    }
    Execute(spin);
    Capture();
  }
  void Capture() {
    std::vector<v1::CaptureResponse> capture;
    ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
    v1::IntegrateScanResponse r;
    ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &r).ok());
    pose_ = capture.front().robot_pose();
  }
  grpc::Status Nbv(const std::string& strategy, v1::NextBestViewResponse* response) {
    v1::NextBestViewRequest request;
    request.set_session_id("robot");
    *request.mutable_robot_pose() = pose_;
    request.set_strategy(strategy);
    return planner_stub_->NextBestView(Context().get(), request, response);
  }
  /* Drives the decision's path, integrating the captures taken on the way. */
  v1::MotionResult Execute(const v1::NextBestViewResponse& decision) {
    v1::ExecutePathRequest request;
    for (const auto& p : decision.path()) *request.add_path() = p;
    auto context = Context();
    auto reader = sim_stub_->ExecutePath(context.get(), request);
    v1::ExecutePathProgress progress;
    std::vector<v1::CaptureResponse> capture;
    v1::MotionResult result;
    while (reader->Read(&progress)) {
      if (progress.has_capture()) {
        capture.push_back(progress.capture());
        if (capture.size() == progress.capture().chunk().num_chunks()) {
          v1::IntegrateScanResponse r;
          EXPECT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &r).ok());
          capture.clear();
        }
      }
      if (progress.has_result()) result = progress.result();
    }
    EXPECT_TRUE(reader->Finish().ok());
    pose_ = result.final_pose();
    return result;
  }

  v1::Pose2D pose_;

 public:
  // The episode loop's steps, for RunEpisode.
  bool NbvOk(const std::string& strategy, v1::NextBestViewResponse* response) {
    response->Clear();
    const grpc::Status s = Nbv(strategy, response);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return s.ok();
  }
  v1::MotionResult ExecuteFor(const v1::NextBestViewResponse& decision) { return Execute(decision); }
  /* Tells the planner how the simulator's motion for `decision` ended. */
  grpc::Status Report(const v1::NextBestViewResponse& decision, const v1::MotionResult& motion) {
    v1::ReportOutcomeRequest report;
    report.set_session_id("robot");
    report.set_decision_id(decision.decision_id());
    report.set_outcome(motion.outcome() == v1::MOTION_OUTCOME_REACHED ? v1::OUTCOME_REACHED : v1::OUTCOME_FAILED);
    report.set_travelled_m(motion.travelled_m());
    report.set_sim_time_s(motion.sim_time_s());
    v1::ReportOutcomeResponse ack;
    return planner_stub_->ReportOutcome(Context().get(), report, &ack);
  }
  void CaptureNow() { Capture(); }
};

TEST_F(NbvTest, SaveGoalsAreReachedByTheSimulator) {
  Setup("prof_office");
  int reached = 0;
  for (int step = 0; step < 3; ++step) {
    v1::NextBestViewResponse decision;
    const grpc::Status s = Nbv("s-ave", &decision);
    ASSERT_TRUE(s.ok()) << s.error_message();
    if (decision.done()) break;
    EXPECT_EQ(decision.goal_kind(), v1::GOAL_KIND_OBJECT_VIEW);
    EXPECT_NE(decision.target_instance_id(), 0u);
    EXPECT_FALSE(decision.target_class().empty());
    ASSERT_EQ(decision.candidates_size(), 8);
    EXPECT_GE(decision.path_size(), 2);
    for (int i = 1; i < decision.candidates_size(); ++i) {
      EXPECT_GE(decision.candidates(i - 1).gain(), decision.candidates(i).gain());   // ranked
    }
    bool one_reachable = false;
    for (const auto& c : decision.candidates()) one_reachable = one_reachable || c.reachability() == v1::REACHABILITY_REACHABLE;
    EXPECT_TRUE(one_reachable);
    EXPECT_GT(decision.timings().total_ms(), 0.0);
    const v1::MotionResult motion = Execute(decision);
    EXPECT_EQ(motion.outcome(), v1::MOTION_OUTCOME_REACHED) << motion.detail();
    ASSERT_TRUE(Report(decision, motion).ok());
    EXPECT_TRUE(Report(decision, motion).ok());   // a retry of the same report is acknowledged, and counted once
    reached += motion.outcome() == v1::MOTION_OUTCOME_REACHED;
    Capture();
  }
  EXPECT_GE(reached, 2);
  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("robot");
  v1::SessionStats stats;
  ASSERT_TRUE(planner_stub_->GetSessionStats(Context().get(), stats_request, &stats).ok());
  EXPECT_EQ(stats.views_reached(), static_cast<uint32_t>(reached));   // the repeated reports counted nothing
  v1::ListObjectsRequest list;
  list.set_session_id("robot");
  v1::ListObjectsResponse objects;
  ASSERT_TRUE(planner_stub_->ListObjects(Context().get(), list, &objects).ok());
  int processed = 0;
  for (const auto& o : objects.objects()) processed += o.state() == v1::OBJECT_STATE_PROCESSED;
  EXPECT_GE(processed, 1);
}

/* A collision reported with the pose it stopped at: the planner's next path keeps off the
   spot ahead of it, which the map itself does not hold. */
TEST_F(NbvTest, ACollisionKeepsTheNextPathOffTheSpotAhead) {
  Setup("unit_room");
  v1::NextBestViewResponse first;
  ASSERT_TRUE(NbvOk("s-ave", &first));
  ASSERT_FALSE(first.done());
  ASSERT_GE(first.path_size(), 2);
  const v1::Pose2D& p0 = first.path(0);
  const v1::Pose2D& p1 = first.path(1);
  // The bumped spot lies on the first path: its first leg is longer than the 0.30 m to it.
  ASSERT_GE(std::hypot(p1.x() - p0.x(), p1.y() - p0.y()), 0.30);
  const double yaw = std::atan2(p1.y() - p0.y(), p1.x() - p0.x());
  v1::ReportOutcomeRequest report;
  report.set_session_id("robot");
  report.set_decision_id(first.decision_id());
  report.set_outcome(v1::OUTCOME_COLLISION);
  v1::ReportOutcomeResponse ack;
  // Without the pose the report is refused, naming the field, and changes nothing.
  grpc::Status s = planner_stub_->ReportOutcome(Context().get(), report, &ack);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("final_pose"), std::string::npos) << s.error_message();
  report.mutable_final_pose()->set_x(p0.x());
  report.mutable_final_pose()->set_y(p0.y());
  report.mutable_final_pose()->set_yaw(yaw);
  s = planner_stub_->ReportOutcome(Context().get(), report, &ack);
  ASSERT_TRUE(s.ok()) << s.error_message();
  // The bumped cell lies 0.25 + 0.05 m ahead; cells within 0.25 m of it are blocked, so no
  // point of the next path beyond the robot's own 0.25 m comes within 0.2 m of it (a
  // cell's half diagonal of slack). Without the bump the next path passes 0.13 m from it.
  const double bx = p0.x() + 0.30 * std::cos(yaw), by = p0.y() + 0.30 * std::sin(yaw);
  v1::NextBestViewResponse next;
  ASSERT_TRUE(NbvOk("s-ave", &next));
  ASSERT_FALSE(next.done()) << v1::DoneReason_Name(next.done_reason()) << ": " << next.done_detail();
  ASSERT_GE(next.path_size(), 2);
  double closest = 1e9;
  for (int i = 1; i < next.path_size(); ++i) {
    const v1::Pose2D& a = next.path(i - 1);
    const v1::Pose2D& b = next.path(i);
    for (int k = 0; k <= 200; ++k) {
      const double x = a.x() + (b.x() - a.x()) * k / 200.0, y = a.y() + (b.y() - a.y()) * k / 200.0;
      if (std::hypot(x - p0.x(), y - p0.y()) <= 0.25) continue;
      closest = std::min(closest, std::hypot(x - bx, y - by));
    }
  }
  EXPECT_GE(closest, 0.2);
  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("robot");
  v1::SessionStats stats;
  ASSERT_TRUE(planner_stub_->GetSessionStats(Context().get(), stats_request, &stats).ok());
  EXPECT_EQ(stats.views_failed(), 1u);
}

TEST_F(NbvTest, AveAndBadRequests) {
  Setup("unit_room");
  v1::NextBestViewResponse decision;
  ASSERT_TRUE(Nbv("ave", &decision).ok());
  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("robot");
  v1::SessionStats before;
  ASSERT_TRUE(planner_stub_->GetSessionStats(Context().get(), stats_request, &before).ok());

  const auto expect = [&](v1::NextBestViewRequest request, grpc::StatusCode code, const std::string& field) {
    v1::NextBestViewResponse response;
    const grpc::Status s = planner_stub_->NextBestView(Context().get(), request, &response);
    EXPECT_EQ(s.error_code(), code) << s.error_message();
    EXPECT_NE(s.error_message().find(field), std::string::npos) << s.error_message();
  };
  v1::NextBestViewRequest good;
  good.set_session_id("robot");
  *good.mutable_robot_pose() = pose_;
  auto r = good;
  r.set_strategy("greedy");
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "strategy");
  r = good;
  r.set_gain_metric("volume");
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "gain_metric");
  r = good;
  r.mutable_robot_pose()->set_x(std::nan(""));
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "robot_pose.x");
  r = good;
  r.mutable_parameters()->set_num_candidates(2);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "parameters.num_candidates");
  r = good;
  r.set_planning_time_limit_s(0.001);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "planning_time_limit_s");
  r = good;
  r.set_target_instance_id(999);
  expect(r, grpc::StatusCode::NOT_FOUND, "target_instance_id");
  r.set_strategy("frontier");   // frontier goals have no target object
  r.set_target_instance_id(1);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "target_instance_id");
  r = good;
  r.mutable_frontier()->set_weight_heading(11.0);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "frontier.weight_heading");
  r = good;
  r.mutable_robot_pose()->set_x(5000.0);   // beyond the key range (1638.4 m at 5 cm)
  expect(r, grpc::StatusCode::OUT_OF_RANGE, "robot_pose");
  r = good;
  r.mutable_parameters()->set_gain_rays_h(4096);
  r.mutable_parameters()->set_gain_rays_v(4096);
  expect(r, grpc::StatusCode::RESOURCE_EXHAUSTED, "parameters");
  r.mutable_parameters()->set_gain_rays_h(2048);
  r.mutable_parameters()->set_gain_rays_v(2048);
  r.set_planning_time_limit_s(0.05);
  expect(r, grpc::StatusCode::DEADLINE_EXCEEDED, "planning time ran out");   // 33 M rays do not fit 50 ms
  v1::SessionStats after;
  ASSERT_TRUE(planner_stub_->GetSessionStats(Context().get(), stats_request, &after).ok());
  EXPECT_EQ(after.map_checksum(), before.map_checksum());
  EXPECT_EQ(after.decisions(), before.decisions());
  EXPECT_EQ(after.objects_processed(), before.objects_processed());
}

/* Runs the episode loop — decide, drive, report, capture — until DONE or `max_steps`;
   counts the frontier goals among the steps. */
int RunEpisode(NbvTest& t, const std::string& strategy, int max_steps, v1::NextBestViewResponse* last,
               int* frontier_goals = nullptr) {
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    if (!t.NbvOk(strategy, last) || last->done()) break;
    if (last->goal_kind() == v1::GOAL_KIND_FRONTIER) {
      EXPECT_EQ(last->target_instance_id(), 0u);
      EXPECT_EQ(last->candidates_size(), 0);
      EXPECT_GE(last->path_size(), 2 + 4);   // a path to the viewpoint, then the look-around turns
      if (frontier_goals != nullptr) ++*frontier_goals;
    }
    const v1::MotionResult motion = t.ExecuteFor(*last);
    EXPECT_TRUE(t.Report(*last, motion).ok());
    t.CaptureNow();
  }
  return steps;
}

TEST_F(NbvTest, FrontierStrategyExploresAndEndsWithAReason) {
  Setup("unit_room");
  v1::NextBestViewResponse last;
  int frontier_goals = 0;
  const int steps = RunEpisode(*this, "frontier", 40, &last, &frontier_goals);
  EXPECT_GE(steps, 1);
  EXPECT_EQ(frontier_goals, steps);   // the FE baseline never plans object views
  ASSERT_TRUE(last.done()) << "no DONE after 40 frontier goals in a 4 m room";
  EXPECT_TRUE(last.done_reason() == v1::DONE_REASON_ALL_OBJECTS_PROCESSED_AND_NO_FRONTIER ||
              last.done_reason() == v1::DONE_REASON_NO_REACHABLE_FRONTIER ||
              last.done_reason() == v1::DONE_REASON_EXPLORED)
      << last.done_detail();
  // The frontiers the answer leaves are the clusters its detail counts, each with a reason.
  std::smatch counted;
  const std::string& detail = last.done_detail();
  const int clusters =
      std::regex_search(detail, counted, std::regex("([0-9]+) frontier cluster\\(s\\)")) ? std::stoi(counted[1].str()) : 0;
  EXPECT_EQ(last.frontiers_left_size(), clusters) << last.done_detail();
  for (const v1::FrontierLeft& f : last.frontiers_left()) {
    EXPECT_NE(f.why(), v1::FrontierLeft::WHY_UNSPECIFIED);
    EXPECT_GE(f.cells(), 10u);   // the default smallest cluster
    EXPECT_LT(std::abs(f.x()), 3.0);   // in the 4 m room, around the origin
    EXPECT_LT(std::abs(f.y()), 3.0);
  }
  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("robot");
  v1::SessionStats stats;
  ASSERT_TRUE(planner_stub_->GetSessionStats(Context().get(), stats_request, &stats).ok());
  EXPECT_GE(stats.views_reached(), 1u);
}

TEST_F(NbvTest, SaveFindsTheObjectHiddenBehindThePartitionThroughFrontiers) {
  Setup("unit_room");
  v1::NextBestViewResponse last;
  int frontier_goals = 0;
  RunEpisode(*this, "s-ave", 25, &last, &frontier_goals);
  EXPECT_GE(frontier_goals, 1);   // the partition hides it from every object view
  v1::ListObjectsRequest list;
  list.set_session_id("robot");
  v1::ListObjectsResponse objects;
  ASSERT_TRUE(planner_stub_->ListObjects(Context().get(), list, &objects).ok());
  bool found = false;
  for (const auto& o : objects.objects()) found = found || o.instance_id() == 3;   // unit_boxes, behind the partition
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace save
