#include "server/api/planner_requests.h"

#include "server/api/nbv_messages.h"

#include <limits>

#include <gtest/gtest.h>

namespace save::planner {
namespace {

TEST(PlannerRequestsTest, EmptyCreateSessionGivesTheDocumentedDefaults) {
  SessionConfig config;
  ASSERT_TRUE(ResolveSessionConfig(v1::CreateSessionRequest(), &config).ok());
  EXPECT_EQ(config.resolution_m, 0.05);
  EXPECT_EQ(config.sensor_model.prob_hit, 0.7);
  EXPECT_EQ(config.sensor_model.prob_miss, 0.4);
  EXPECT_EQ(config.sensor_model.clamp_min, 0.12);
  EXPECT_EQ(config.sensor_model.clamp_max, 0.97);
  EXPECT_EQ(config.sensor_model.max_range_m, 5.0);  // from the camera's range_max_m
  EXPECT_EQ(config.camera.height_m, 0.6);
}

TEST(PlannerRequestsTest, CreateSessionRejectsBadFieldsByName) {
  SessionConfig config;
  v1::CreateSessionRequest r1;
  r1.set_resolution_m(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(ResolveSessionConfig(r1, &config).error_message(), "field 'resolution_m': must be finite (got nan)");
  v1::CreateSessionRequest r2;
  r2.set_resolution_m(0.001);
  EXPECT_EQ(ResolveSessionConfig(r2, &config).error_message(), "field 'resolution_m': must be in [0.01, 1] (got 0.001)");
  v1::CreateSessionRequest r3;
  r3.mutable_sensor_model()->set_prob_hit(0.3);
  EXPECT_NE(ResolveSessionConfig(r3, &config).error_message().find("sensor_model.prob_hit"), std::string::npos);
  v1::CreateSessionRequest r4;
  r4.set_session_id("bad id!");
  EXPECT_NE(ResolveSessionConfig(r4, &config).error_message().find("session_id"), std::string::npos);
  v1::CreateSessionRequest r5;
  r5.mutable_resume()->set_octree("x");
  EXPECT_EQ(ResolveSessionConfig(r5, &config).error_message(),
            "field 'resume': needs both octree and semantic_layer, or neither");
  v1::CreateSessionRequest r6;
  r6.mutable_camera()->set_width_px(5);
  EXPECT_NE(ResolveSessionConfig(r6, &config).error_message().find("camera.width_px"), std::string::npos);
  // Unset, the sensor model's range is the camera's, and a refusal names the camera's field.
  v1::CreateSessionRequest r7;
  r7.mutable_camera()->set_range_min_m(0.02);
  r7.mutable_camera()->set_range_max_m(0.05);
  EXPECT_EQ(ResolveSessionConfig(r7, &config).error_message(),
            "field 'camera.range_max_m': must be in [0.1, 100] (got 0.05) (sensor_model.max_range_m is unset and "
            "takes the camera's range)");
  r7.mutable_sensor_model()->set_max_range_m(0.05);
  EXPECT_EQ(ResolveSessionConfig(r7, &config).error_message(), "field 'sensor_model.max_range_m': must be in [0.1, 100] (got 0.05)");
}

TEST(PlannerRequestsTest, NextBestViewChecks) {
  v1::NextBestViewRequest r;
  r.set_session_id("s1");
  EXPECT_EQ(CheckNextBestView(r).error_message(), "field 'robot_pose': is required");
  r.mutable_robot_pose()->set_x(1.0);
  EXPECT_TRUE(CheckNextBestView(r).ok());
  r.mutable_parameters()->set_layout(static_cast<v1::CandidateLayout>(9));
  EXPECT_EQ(CheckNextBestView(r).error_message(), "field 'parameters.layout': unknown enum value 9");
  r.mutable_parameters()->set_layout(v1::CANDIDATE_LAYOUT_SPHERE);
  r.set_planning_time_limit_s(0.001);
  EXPECT_NE(CheckNextBestView(r).error_message().find("planning_time_limit_s"), std::string::npos);
}

TEST(PlannerRequestsTest, NextBestViewNamesAndTunablesMeetTheCoreRules) {
  v1::NextBestViewRequest r;
  r.mutable_robot_pose()->set_x(1.0);
  NbvRequest nbv;
  ASSERT_TRUE(ResolveNbvRequest(r, &nbv).ok());
  EXPECT_EQ(nbv.strategy_name, "s-ave");   // the empty name is the registry's first
  EXPECT_EQ(nbv.metric->name, "unobserved-voxel");
  EXPECT_EQ(nbv.parameters.num_candidates, 8);
  r.set_strategy("greedy");
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(),
            "field 'strategy': unknown name 'greedy' (known: s-ave, ave, frontier, s-ave-plus)");
  r.set_strategy("ave");
  r.set_gain_metric("volume");
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(),
            "field 'gain_metric': unknown name 'volume' (known: unobserved-voxel, average-entropy, occlusion-aware, "
            "rear-side-voxel, rear-side-entropy, proximity-count, area-factor, visible-surface)");
  r.clear_gain_metric();
  r.mutable_parameters()->set_offset_m(-1.0);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(), "field 'parameters.offset_m': must be in [0, 5] (got -1)");
  r.mutable_parameters()->clear_offset_m();
  r.mutable_parameters()->set_num_candidates(2);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(), "field 'parameters.num_candidates': must be in [3, 256] (got 2)");
  // 4e9 saturates to INT_MAX instead of wrapping to a negative count.
  r.mutable_parameters()->set_num_candidates(4000000000u);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(),
            "field 'parameters.num_candidates': must be in [3, 256] (got 2147483647)");
  // 256 x 4096 x 4096 rays: each value in range, together too much work.
  r.mutable_parameters()->set_num_candidates(256);
  r.mutable_parameters()->set_gain_rays_h(4096);
  r.mutable_parameters()->set_gain_rays_v(4096);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  r.clear_parameters();
  r.mutable_frontier()->set_max_reached(101);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(), "field 'frontier.max_reached': must be in [1, 100] (got 101)");
  r.clear_frontier();
  r.set_strategy("frontier");
  r.set_target_instance_id(4);
  EXPECT_EQ(ResolveNbvRequest(r, &nbv).error_message(),
            "field 'target_instance_id': this strategy plans no views of objects; leave it 0");
}

TEST(PlannerRequestsTest, ReportOutcomeChecks) {
  v1::ReportOutcomeRequest r;
  r.set_session_id("s1");
  EXPECT_EQ(CheckReportOutcome(r).error_message(), "field 'decision_id': is required");
  r.set_decision_id(3);
  EXPECT_EQ(CheckReportOutcome(r).error_message(), "field 'outcome': is required (got the UNSPECIFIED value)");
  r.set_outcome(v1::OUTCOME_REACHED);
  EXPECT_TRUE(CheckReportOutcome(r).ok());
  r.set_travelled_m(-1.0);
  EXPECT_NE(CheckReportOutcome(r).error_message().find("travelled_m"), std::string::npos);
  r.set_travelled_m(0.0);
  // A collision needs the pose it happened at: the obstacle lies ahead of it.
  r.set_outcome(v1::OUTCOME_COLLISION);
  EXPECT_EQ(CheckReportOutcome(r).error_message(),
            "field 'final_pose': is required with OUTCOME_COLLISION: the obstacle lies ahead of it");
  r.mutable_final_pose()->set_x(1.0);
  EXPECT_TRUE(CheckReportOutcome(r).ok());
  r.set_outcome(static_cast<v1::Outcome>(4));
  EXPECT_NE(CheckReportOutcome(r).error_message().find("outcome"), std::string::npos);
}

}  // namespace
}  // namespace save::planner
