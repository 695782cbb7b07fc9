// The strategy registry, the decision's parameter table and the rules the core's options
// check themselves.
#include <limits>

#include <gtest/gtest.h>

#include "server/session/session.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/nbv_parameters.h"
#include "server/nbv/strategy.h"

namespace save::planner {
namespace {

TEST(StrategyRegistryTest, TheBuiltInsInOrderWithTheirLabels) {
  const std::vector<const StrategyEntry*> all = StrategyRegistry::Global().All();
  ASSERT_GE(all.size(), 3u);
  EXPECT_EQ(all[0]->info.name, "s-ave");
  EXPECT_EQ(all[0]->info.label, "S-AvE");
  EXPECT_EQ(all[1]->info.label, "AVE");
  EXPECT_EQ(all[2]->info.name, "frontier");
  EXPECT_EQ(all[2]->info.label, "FE");
  EXPECT_EQ(StrategyRegistry::Global().Find(""), all[0]);   // the default
  EXPECT_EQ(StrategyRegistry::Global().Find("greedy"), nullptr);
  EXPECT_TRUE(FindStrategy("ave")->ViewsObjects());
  EXPECT_FALSE(FindStrategy("frontier")->ViewsObjects());
  // Every field a strategy reads is a row of the table.
  for (const StrategyEntry* e : all) {
    for (const std::string& field : e->info.parameters) EXPECT_NE(FindParameter(field), nullptr) << field;
  }
}

/* A circle 1 m across around the observed box's centre, whatever the object. */
class Small final : public Strategy {
 public:
  ViewCircle ViewsOf(const ObservedObject& object, const StrategyContext&) const override {
    ViewCircle c;
    c.centre = (0.5 * (object.box_min + object.box_max)).head<2>();
    c.radius_m = 0.5;
    return c;
  }
};

StrategyInfo SmallInfo(const std::string& name) {
  return {name, "Small", "a 1 m circle", {"parameters.num_candidates"}, [] { return std::make_unique<Small>(); }};
}

TEST(StrategyRegistryTest, RegisteringChecksTheEntry) {
  StrategyRegistry registry;
  std::string error;
  EXPECT_FALSE(registry.Register(SmallInfo("Small"), &error));
  EXPECT_EQ(error, "strategy name 'Small' must be 1-32 of a-z, 0-9 and '-', not starting or ending with '-'");
  EXPECT_FALSE(registry.Register(SmallInfo("-x"), &error));
  StrategyInfo unknown_field = SmallInfo("small");
  unknown_field.parameters = {"parameters.radius_m"};
  EXPECT_FALSE(registry.Register(unknown_field, &error));
  EXPECT_EQ(error, "strategy 'small' reads 'parameters.radius_m', which no decision parameter is called");
  StrategyInfo no_factory = SmallInfo("small");
  no_factory.make = nullptr;
  EXPECT_FALSE(registry.Register(no_factory, &error));
  EXPECT_EQ(error, "strategy 'small' has no factory");
  StrategyInfo no_label = SmallInfo("small");
  no_label.label.clear();
  EXPECT_FALSE(registry.Register(no_label, &error));

  ASSERT_TRUE(registry.Register(SmallInfo("small"), &error)) << error;
  EXPECT_FALSE(registry.Register(SmallInfo("small"), &error));
  EXPECT_EQ(error, "strategy 'small' is registered already");
  const StrategyEntry* small = registry.Find("small");
  ASSERT_NE(small, nullptr);
  EXPECT_EQ(registry.Find(""), small);   // the first registered is the default
  ObservedObject box{{1.0, 2.0, 0.0}, {2.0, 4.0, 1.0}, {}, "chair"};
  const ViewCircle circle = small->strategy->ViewsOf(box, StrategyContext{});
  EXPECT_DOUBLE_EQ(circle.centre.x(), 1.5);
  EXPECT_DOUBLE_EQ(circle.centre.y(), 3.0);
  EXPECT_DOUBLE_EQ(circle.radius_m, 0.5);
  // The base class's default is AVE's circle: R' = sqrt(X'^2 + Y'^2) with
  // X' = 0.5 + 0.1 + 0.6 = 1.2 and Y' = 1.0 + 0.1 + 0.6 = 1.7, so R' = 2.0809.
  const ViewCircle ave = Strategy().ViewsOf(box, StrategyContext{});
  EXPECT_NEAR(ave.radius_m, std::sqrt(1.2 * 1.2 + 1.7 * 1.7), 1e-9);
}

TEST(GainMetricRegistryTest, RegisteringChecksTheEntry) {
  std::string error;
  // Nothing here is registered: the other tests see the built-ins only.
  EXPECT_FALSE(RegisterGainMetric({"half-made", "no walk", nullptr, nullptr}, &error));
  EXPECT_EQ(error, "gain metric 'half-made' needs both its compute and its make function (GainMetricOf makes them)");
  EXPECT_EQ(FindGainMetric("half-made"), nullptr);
  GainMetricInfo copy = *FindGainMetric("area-factor");
  copy.description.clear();
  EXPECT_FALSE(RegisterGainMetric(copy, &error));
  EXPECT_EQ(error, "gain metric 'area-factor' needs a description");
  EXPECT_FALSE(RegisterGainMetric(*FindGainMetric("area-factor"), &error));
  EXPECT_EQ(error, "gain metric 'area-factor' is registered already");
  copy = *FindGainMetric("area-factor");
  copy.name = "Area";
  EXPECT_FALSE(RegisterGainMetric(copy, &error));
  EXPECT_EQ(GainMetrics().All().size(), 8u);
}

TEST(NbvParametersTest, TheTableGivesTheStructsDefaultsAndRanges) {
  const ParameterInfo* n = FindParameter("parameters.num_candidates");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->default_value, 8);
  EXPECT_EQ(n->min, 3);
  EXPECT_EQ(n->max, 256);
  EXPECT_EQ(FindParameter("frontier.max_reached")->default_value, 2);
  EXPECT_EQ(FindParameter("budget.max_views")->default_value, 0);
  EXPECT_EQ(FindParameter("radius"), nullptr);

  NbvParameters p;
  FieldError error;
  EXPECT_TRUE(p.IsValid(&error));
  EXPECT_EQ(p.RaysPerObject(), 8.0 * 320 * 240);   // 614,400
  p.sphere = true;
  EXPECT_EQ(p.RaysPerObject(), 3.0 * 8 * 320 * 240);
  p.gain_threshold = std::nan("");
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.field, "parameters.gain_threshold");
  EXPECT_EQ(error.problem, "must be finite (got nan)");
  p = NbvParameters();
  p.num_candidates = 256;
  p.gain_rays_h = p.gain_rays_v = 450;   // 256 x 450 x 450 = 51,840,000 > 50,000,000
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.kind, FieldError::Kind::kTooMuchWork);
  p.gain_rays_v = 434;   // 256 x 450 x 434 = 49,996,800
  EXPECT_TRUE(p.IsValid(&error));

  Budget b;
  b.max_sim_time_s = -1;
  EXPECT_FALSE(b.IsValid(&error));
  EXPECT_EQ(error.field, "budget.max_sim_time_s");
}

TEST(SessionConfigTest, TheRulesOfAMap) {
  SessionConfig c;
  FieldError error;
  EXPECT_TRUE(c.IsValid(&error));
  c.sensor_model.free_threshold = 0.6;   // above the occupied threshold of 0.5
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error.field, "sensor_model.free_threshold");
  EXPECT_EQ(error.problem, "must not exceed occupied_threshold");
  c = SessionConfig();
  c.sensor_model.clamp_min = 0.45;   // above prob_miss 0.4: clamping must enclose it
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error.field, "sensor_model.clamp_min");
  c = SessionConfig();
  c.sensor_model.prob_hit = 0.5;   // the open interval (0.5, 1)
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error.problem, "must be in (0.5, 1) (got 0.5)");
  c = SessionConfig();
  c.resolution_m = 0.01;
  c.sensor_model.max_range_m = 20.0;   // 2,000 voxels: the limit
  EXPECT_TRUE(c.IsValid(&error));
  c.sensor_model.max_range_m = 20.02;   // 2,002
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error.field, "sensor_model.max_range_m");
}

}  // namespace
}  // namespace save::planner

namespace save::planner {
namespace {

TEST(SavePlusTest, RingsFromTheObjectsEdgeOutToDmaxBesideSavesCircle) {
  const Strategy* plus = FindStrategy("s-ave-plus");
  ASSERT_NE(plus, nullptr);
  const Ontology none;   // an unknown class: S-AvE falls back to AVE's circle
  StrategyContext c;
  c.ontology = &none;
  const ObservedObject box{{0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, "crate"};
  const std::vector<ViewCircle> circles = plus->CirclesOf(box, c);
  // AVE's radius hypot(0.5 + 0.1 + 0.6, same) = 1.6971 first; then from the box's half
  // diagonal 0.7071 + the robot's 0.25 + 0.35 = 1.3071 in 0.35 m steps up to
  // 0.7071 + Dmax 2.5 = 3.2071, leaving out 1.6571 (within half a step of 1.6971).
  ASSERT_EQ(circles.size(), 6u);
  const double expected[] = {1.697056, 1.307107, 2.007107, 2.357107, 2.707107, 3.057107};
  for (size_t i = 0; i < circles.size(); ++i) {
    EXPECT_NEAR(circles[i].radius_m, expected[i], 1e-6) << i;
    EXPECT_EQ(circles[i].centre, circles[0].centre);
  }
}

TEST(SavePlusTest, ViewsBesideEachSideAndCornerOnThreeLines) {
  const Strategy* plus = FindStrategy("s-ave-plus");
  StrategyContext c;   // the default robot: radius 0.25 m
  // A 1.0 x 0.5 m box around the origin.
  const ObservedObject box{{-0.5, -0.25, 0}, {0.5, 0.25, 1}, {0, 0, 0.5}, "crate"};
  const std::vector<Pose2D> views = plus->ViewsBeside(box, c);
  // Per line: ceil(1.0 / 0.3) = 4 views along each long side, ceil(0.5 / 0.3) = 2 along
  // each short one, and 4 corners: 16; lines at 0.25, 0.35 and 0.70 m from the box.
  // Then, along each of the 4 sides, 7 steps of 0.35 m out to Dmax (2.5 m) before its
  // start and past its end.
  ASSERT_EQ(views.size(), 48u + 4 * 7 * 2);
  // The first line starts along the south side (y = -0.25 - 0.25), facing north, at the
  // quarter points' centres x = -0.375, -0.125, 0.125, 0.375.
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(views[i].x, -0.375 + 0.25 * i, 1e-12) << i;
    EXPECT_NEAR(views[i].y, -0.5, 1e-12) << i;
    EXPECT_NEAR(views[i].yaw, M_PI / 2, 1e-12) << i;
  }
  // Then the south-west corner, 0.25 m out on the diagonal, facing the centre.
  EXPECT_NEAR(views[4].x, -0.5 - 0.25 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(views[4].y, -0.25 - 0.25 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(views[4].yaw, std::atan2(0.25 + 0.25 / std::sqrt(2.0), 0.5 + 0.25 / std::sqrt(2.0)), 1e-12);
  // The east side (x = 0.5 + 0.25) faces west, at y = -0.125 and 0.125.
  EXPECT_NEAR(views[5].x, 0.75, 1e-12);
  EXPECT_NEAR(views[5].y, -0.125, 1e-12);
  EXPECT_NEAR(std::abs(views[5].yaw), M_PI, 1e-12);
  // The third line's first view: 0.70 m south of the box.
  EXPECT_NEAR(views[32].y, -0.25 - 0.70, 1e-12);
  // Along the south side, a voxel south of it: 0.35 m before its west end facing east,
  // and 0.35 m past its east end facing west.
  EXPECT_NEAR(views[48].x, -0.85, 1e-12);
  EXPECT_NEAR(views[48].y, -0.30, 1e-12);
  EXPECT_NEAR(views[48].yaw, 0.0, 1e-12);
  EXPECT_NEAR(views[49].x, 0.85, 1e-12);
  EXPECT_NEAR(views[49].y, -0.30, 1e-12);
  EXPECT_NEAR(std::abs(views[49].yaw), M_PI, 1e-12);
  // The last: along the west side (x = -0.5 - 0.05), 2.45 m past its south end, facing north.
  EXPECT_NEAR(views.back().x, -0.55, 1e-12);
  EXPECT_NEAR(views.back().y, -0.25 - 2.45, 1e-12);
  EXPECT_NEAR(views.back().yaw, M_PI / 2, 1e-12);
  // The baselines have none.
  EXPECT_TRUE(FindStrategy("s-ave")->ViewsBeside(box, c).empty());
}

TEST(SavePlusTest, UtilityIsTheShareOfThePredictedSurfacePerSecondOfTravelPlusAMetresDrive) {
  const Strategy* plus = FindStrategy("s-ave-plus");
  StrategyContext c;
  c.robot = {0, 0, 0};
  // A 1 x 1 x 1 m box: top and four sides, 5 m^2 = 2000 voxels of 5 cm.
  ViewCircle target;
  target.box_min = {0, 0, 0};
  target.box_max = {1, 1, 1};
  // 5 m at 0.12 m/s plus the 1 m overhead: 50 s; the turn to face (3, 4), 0.927295 rad at
  // 2 rad/s, 0.463648 s; no turn at the goal. 1000 voxels are half the box's surface.
  const double heading = std::atan2(4.0, 3.0);
  EXPECT_NEAR(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.5 / 50.463648, 1e-9);
  // A view the budget's time left cannot reach (41.67 s of driving and 0.46 s of turning
  // at the least) adds nothing; one it can is unchanged.
  c.time_left_s = 42.0;
  EXPECT_EQ(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.0);
  c.time_left_s = 42.2;
  EXPECT_NEAR(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.5 / 50.463648, 1e-9);
  // With the navigation grid's path, 7 m round something (58.33 s at 0.12 m/s), the drive
  // is the path's; a path shorter than the straight line (a grid cell's rounding) does
  // not make it shorter.
  c.time_left_s = std::numeric_limits<double>::infinity();
  c.grid_path_m = [](const Pose2D&) { return 7.0; };
  EXPECT_NEAR(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.5 / (7.0 / 0.12 + 0.463648 + 1.0 / 0.12), 1e-9);
  c.grid_path_m = [](const Pose2D&) { return 4.9; };
  EXPECT_NEAR(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.5 / 50.463648, 1e-9);
  c.grid_path_m = [](const Pose2D&) { return -1.0; };   // not connected by the grid: the line
  EXPECT_NEAR(plus->Utility(1000.0, {3, 4, heading}, target, c), 0.5 / 50.463648, 1e-9);
  // The default ranks by gain alone.
  EXPECT_DOUBLE_EQ(FindStrategy("s-ave")->Utility(1000.0, {3, 4, heading}, target, c), 1000.0);
  // s-ave-plus weighs the three nearest objects per decision, the paper's strategies one.
  EXPECT_EQ(plus->TargetsWeighed(), 3);
  EXPECT_EQ(FindStrategy("s-ave")->TargetsWeighed(), 1);
}

TEST(SavePlusTest, UnderABudgetASmallRefinementWaitsForTheFrontiers) {
  const Strategy* plus = FindStrategy("s-ave-plus");
  StrategyContext c;
  ViewCircle target;   // 1 x 1 x 1 m: 2000 voxels of predicted surface, 5 % of it 100
  target.box_min = {0, 0, 0};
  target.box_max = {1, 1, 1};
  // Without a budget nothing waits.
  EXPECT_FALSE(plus->DefersToFrontiers(99.0, 1, target, c));
  c.time_left_s = 120.0;
  EXPECT_TRUE(plus->DefersToFrontiers(99.0, 1, target, c));
  EXPECT_FALSE(plus->DefersToFrontiers(100.0, 1, target, c));
  // An object's first view never waits.
  EXPECT_FALSE(plus->DefersToFrontiers(99.0, 0, target, c));
  EXPECT_FALSE(FindStrategy("s-ave")->DefersToFrontiers(1.0, 3, target, c));
}

TEST(SavePlusTest, UnderABudgetTheNearestObjectNotViewedYetIsWeighedToo) {
  StrategyContext c;
  EXPECT_FALSE(FindStrategy("s-ave-plus")->WeighsNearestUnviewed(c));   // no budget
  c.time_left_s = 120.0;
  EXPECT_TRUE(FindStrategy("s-ave-plus")->WeighsNearestUnviewed(c));
  for (const char* paper : {"s-ave", "ave", "frontier"}) {
    EXPECT_FALSE(FindStrategy(paper)->WeighsNearestUnviewed(c)) << paper;
  }
}

TEST(SavePlusTest, AnObjectSaturatesBelowItsShareOfThePredictedSurface) {
  const Strategy* plus = FindStrategy("s-ave-plus");
  NbvParameters p;
  plus->SetDefaults(&p);
  EXPECT_EQ(p.num_candidates, 16);
  EXPECT_EQ(p.views_per_object, 6);
  EXPECT_EQ(p.gain_rays_h, 160);
  EXPECT_EQ(p.gain_rays_v, 120);
  EXPECT_EQ(plus->DefaultMetric(), "visible-surface");
  EXPECT_EQ(plus->EndReason(), DoneReason::kCoverageSaturated);
  StrategyContext c;   // 5 cm voxels
  ViewCircle cube;
  cube.box_max = {1, 1, 1};
  // Top 1 m^2 and four sides 4 m^2: 2000 voxels; 0.005 of them is 10 (over the 5-voxel floor).
  std::string why;
  EXPECT_TRUE(plus->Saturated(9.9, 1, cube, p, c, &why));
  EXPECT_NE(why.find("below 10 (0.005 of the predicted 2000)"), std::string::npos) << why;
  EXPECT_FALSE(plus->Saturated(10.0, 1, cube, p, c, &why));
  // A 20 cm cube: 0.2 m^2, 80 voxels, 0.4 of a voxel: the floor of 0.0125 m^2 (5 voxels) holds.
  ViewCircle small;
  small.box_max = {0.2, 0.2, 0.2};
  EXPECT_TRUE(plus->Saturated(4.9, 1, small, p, c, &why));
  EXPECT_FALSE(plus->Saturated(5.0, 1, small, p, c, &why));
  // The paper's strategies: the absolute threshold.
  EXPECT_TRUE(FindStrategy("s-ave")->Saturated(999.0, 1, cube, p, c, &why));
  EXPECT_EQ(why, "reconstructed: best reachable gain 999 below the threshold 1000");
  // Before a view of its own an object saturates only when no view adds anything: the
  // paper's strategies judge the gain alone.
  EXPECT_FALSE(plus->Saturated(0.1, 0, cube, p, c, &why));
  EXPECT_FALSE(plus->Saturated(4.9, 0, small, p, c, &why));
  EXPECT_TRUE(plus->Saturated(0.0, 0, cube, p, c, &why));
  EXPECT_NE(why.find("adds 0 surface voxels, below 10"), std::string::npos) << why;
  EXPECT_TRUE(FindStrategy("s-ave")->Saturated(999.0, 0, cube, p, c, &why));
}

TEST(SavePlusTest, FrontierViewpointsStandWhereTheCameraSeesTheFloor) {
  StrategyContext c;   // camera 0.6 m up, level, 60 x 46.8 degrees: tan(23.4 deg) = 0.433013
  FrontierParams f;
  FindStrategy("s-ave-plus")->FrontierStyle(c, &f);
  EXPECT_NEAR(f.view_distance_m, 0.6 / 0.433013 + 0.5, 1e-5);
  EXPECT_TRUE(f.cost_aware);
  FrontierParams fe;
  FindStrategy("frontier")->FrontierStyle(c, &fe);
  EXPECT_EQ(fe.view_distance_m, 0.0);
  EXPECT_FALSE(fe.cost_aware);
}

}  // namespace
}  // namespace save::planner
