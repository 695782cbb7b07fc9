// "s-ave-plus": S-AvE's semantic views (the circle's centre and size from the object's
// typical size in the ontology), plus what a study of the five worlds found missing
// (docs/algorithms.md, "s-ave-plus", has the measurements behind each choice):
//   - rings of candidates from just outside the object out to S-AvE's radius, so that an
//     object in a small room still has views the robot can stand at, and views close to
//     each side of the observed box, for what only shows from near (under a desk top);
//   - gain counted as the object surface a view can reveal ("visible-surface": the
//     distinct unknown voxels the rays meet first in the object's box), not the air
//     behind it;
//   - views of an object until its coverage saturates: it is processed once the best
//     reachable view would add less than parameters.coverage_share of its predicted
//     visible surface, so a monitor and a wardrobe are judged on their own scale, and
//     not before a view of its own while any view would add to it;
//   - re-visits (up to 6 reached views per object);
//   - views ranked by utility = (gain / the object's predicted surface) / (travel time +
//     the time of a 1 m drive), over the three nearest unsaturated objects (under a time
//     budget, and the nearest not viewed yet);
//   - frontier viewpoints set back from the frontier so the camera sees it, ranked by
//     size per distance;
//   - DONE_REASON_COVERAGE_SATURATED when every object is saturated and nothing is left.
#include <algorithm>
#include <cmath>

#include "server/nbv/strategy.h"

namespace save::planner {
namespace {

// Ring spacing: 0.35 m, a little more than a robot radius, so that a wall or a chair that
// blocks one ring's views leaves the next ring's free.
constexpr double kRingStepM = 0.35;
// At most this many rings besides S-AvE's own circle: from the object's edge plus the
// robot out to Dmax beyond the object's edge (6 rings with the default 2.5 m).
constexpr int kMaxRings = 8;
// Between a view and the object's box, beyond the robot's own radius: the inflation of
// the navigation grid and the 0.1 m a goal may be missed by.
constexpr double kViewClearanceM = 0.35;
// Every view costs at least the time of a 1 m drive (the turn and the stop at the goal,
// the pose error on arrival), so a view next to the robot with a sliver of gain does not
// outrank a view that sees a whole side a few metres away.
constexpr double kViewOverheadM = 1.0;
// Below this area (0.0125 m^2, five 5 cm voxels) a view's new surface is within what depth
// noise and pose error can fake.
constexpr double kMinNewSurfaceM2 = 0.0125;
// Reached views of one object before it counts as visited: six views 60 degrees apart
// go all round it.
constexpr int kViewsPerObject = 6;
// Views beside the object's sides stand on lines this far beyond the robot's radius from
// its observed box: at the radius itself, where only an overhang the robot fits under (a
// desk top above its height) lets it stand, and the camera sees under the top past the
// aprons; one voxel further out than the navigation grid's inflation (radius + a voxel),
// the nearest it may stand beside a side that goes down to the floor; and one ring step
// beyond that, for when a chair stands in the way (ViewsBeside: the radius plus 0, two
// voxels, and two voxels plus the ring step).
//
// Spacing of the views along a side: at the second line's 0.35 m the camera's 60-degree
// field covers 0.4 m of the side, so neighbouring views overlap a little.
constexpr double kSideStepM = 0.3;
// Views along each side, from beyond its ends out to Dmax, this far apart (a ring step: where
// a chair or a wall stands on one, the next may be free), a voxel outside the side's plane
// and facing along it: a side that stands close to a wall or to another object shows only
// that way (a chest of drawers' back 9 cm from the wall, seen from a recess along the gap).
constexpr double kAlongStepM = kRingStepM;
// The nearest objects one decision weighs: the first view of a new object (hundreds of
// voxels) then outranks the fifth of the one in front of the robot (tens), so the robot
// sees the room before it refines it; each one more costs its gains every decision.
constexpr int kTargetsWeighed = 3;
// Under a time budget, a view of an object already viewed that adds less than this share of
// its predicted surface waits for the frontiers (DefersToFrontiers): a first view adds a
// fifth to a quarter of an object (phd_office: a desk's 958 of 3540 predicted voxels, the
// shelf's 933 of 5157), so such a refinement is worth under a quarter of finding one more.
// Measured under a 300 s budget (docs/algorithms.md): rococolab 0.438 -> 0.526, the robot
// leaving the first room 100 s earlier; prof_office +0.004, phd_office -0.003,
// test_apartment_2 -0.030, apartment_4 the same.
constexpr double kFineShare = 0.05;
// Frontier viewpoints stand this far beyond where the camera starts to see the floor.
constexpr double kFrontierViewMarginM = 0.5;

class SavePlus final : public Strategy {
 public:
  std::vector<ViewCircle> CirclesOf(const ObservedObject& object, const StrategyContext& c) const override {
    const ViewCircle outer = SaveCircle(object, c.ontology->Find(object.class_name), c.camera, c.camera_xy, c.ave, c.dmax_m);
    // The innermost ring clears the (corrected) box by the robot's radius and the clearance.
    const Eigen::Vector2d half = 0.5 * (outer.box_max - outer.box_min).head<2>();
    const double inner = half.norm() + c.robot_model.footprint.CircumscribedRadiusM() + kViewClearanceM;
    // The outermost ring: the farthest S-AvE would view from (Dmax past the object's edge).
    const double far = std::max(outer.radius_m, half.norm() + c.dmax_m);
    std::vector<ViewCircle> circles = {outer};
    for (int k = 0; k < kMaxRings; ++k) {
      const double r = inner + k * kRingStepM;
      if (r > far) break;
      if (std::abs(r - outer.radius_m) < 0.5 * kRingStepM) continue;   // S-AvE's circle is there already
      ViewCircle ring = outer;
      ring.radius_m = r;
      circles.push_back(ring);
    }
    return circles;
  }

  /* Views close to each side of the object's observed box, facing the side square on, and
     one off each corner facing the centre: what is under a desk top, on a shelf's boards
     or on a side next to a wall is seen from near, where no ring around the corrected
     (square) box passes. Then views along each side from beyond its ends (kAlongStepM). */
  std::vector<Pose2D> ViewsBeside(const ObservedObject& object, const StrategyContext& c) const override {
    const Eigen::Vector2d lo = object.box_min.head<2>(), hi = object.box_max.head<2>();
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    const double robot = c.robot_model.footprint.CircumscribedRadiusM();
    // Each side: from corner `a` along `along` for `length`, outward normal `out`.
    const struct { Eigen::Vector2d a, along, out; double length; } sides[] = {
        {{lo.x(), lo.y()}, {1, 0}, {0, -1}, hi.x() - lo.x()},
        {{hi.x(), lo.y()}, {0, 1}, {1, 0}, hi.y() - lo.y()},
        {{hi.x(), hi.y()}, {-1, 0}, {0, 1}, hi.x() - lo.x()},
        {{lo.x(), hi.y()}, {0, -1}, {-1, 0}, hi.y() - lo.y()},
    };
    std::vector<Pose2D> views;
    const double past_inflation = 2.0 * c.resolution_m;
    for (const double line : {0.0, past_inflation, past_inflation + kRingStepM}) {
      const double offset = robot + line;
      for (const auto& side : sides) {
        const int n = std::max(1, static_cast<int>(std::ceil(side.length / kSideStepM)));
        const double facing = std::atan2(-side.out.y(), -side.out.x());
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d p = side.a + side.along * (side.length * (i + 0.5) / n) + offset * side.out;
          views.push_back({p.x(), p.y(), facing});
        }
        // Off the corner the side starts at, on the diagonal.
        const Eigen::Vector2d corner = side.a + offset * (side.out - side.along).normalized();
        views.push_back({corner.x(), corner.y(), std::atan2(centre.y() - corner.y(), centre.x() - corner.x())});
      }
    }
    // Along each side, a voxel outside it: before its start facing along it, and past its
    // end facing back, at every step out to Dmax.
    for (const auto& side : sides) {
      const Eigen::Vector2d end = side.a + side.along * side.length;
      const double forward = std::atan2(side.along.y(), side.along.x());
      const double back = std::atan2(-side.along.y(), -side.along.x());
      for (int k = 1; k * kAlongStepM <= c.dmax_m + 1e-9; ++k) {
        const Eigen::Vector2d before = side.a - side.along * (k * kAlongStepM) + side.out * c.resolution_m;
        const Eigen::Vector2d past = end + side.along * (k * kAlongStepM) + side.out * c.resolution_m;
        views.push_back({before.x(), before.y(), forward});
        views.push_back({past.x(), past.y(), back});
      }
    }
    return views;
  }

  int TargetsWeighed() const override { return kTargetsWeighed; }

  /* Under a sim-time budget the nearest object without a view of its own competes too: its
     first view adds a fifth to a quarter of it, the three nearest's refinements a few per
     cent, and an object never viewed scores least when the budget ends. Without a budget
     the nearest three are refined first and the others come in turn. */
  bool WeighsNearestUnviewed(const StrategyContext& c) const override { return std::isfinite(c.time_left_s); }

  /* The share of the target's predicted surface the view adds, per second of travel: ORI
     averages objects, so a monitor's 50 new voxels count as much as a wardrobe's 500. The
     drive is the grid path's length where the grid has one (a view on the far side of a
     row of desks is a drive round the row, not the metre across it), never less than the
     straight line. A view the budget's time left cannot reach (at the speed limits: the
     least it can take) adds nothing. */
  double Utility(double gain, const Pose2D& view, const ViewCircle& target, const StrategyContext& c) const override {
    const RobotModel& r = c.robot_model;
    double distance = std::hypot(view.x - c.robot.x, view.y - c.robot.y);
    if (c.grid_path_m) distance = std::max(distance, c.grid_path_m(view));
    const double heading = distance > 1e-6 ? std::atan2(view.y - c.robot.y, view.x - c.robot.x) : c.robot.yaw;
    const double turns = std::abs(WrapAngle(heading - c.robot.yaw)) + std::abs(WrapAngle(view.yaw - heading));
    const double drive = distance / r.max_linear_speed_mps + turns / r.max_angular_speed_radps;
    if (drive > c.time_left_s) return 0.0;
    return gain / PredictedSurfaceVoxels(target, c.resolution_m) / (drive + kViewOverheadM / r.max_linear_speed_mps);
  }

  /* Below its share of the predicted surface, once the object has had a view of its own:
     before that, what the map holds of it was seen in passing, from afar and at grazing
     angles, and a surface seen so (a desk top's underside) may be held free rather than
     unknown, so that no view seems to add to it. */
  bool Saturated(double best_gain, uint32_t views_reached, const ViewCircle& circle, const NbvParameters& p,
                 const StrategyContext& c, std::string* why) const override {
    if (views_reached == 0 && best_gain > 0.0) return false;
    const double voxels = PredictedSurfaceVoxels(circle, c.resolution_m);
    const double threshold = std::max(p.coverage_share * voxels, kMinNewSurfaceM2 / (c.resolution_m * c.resolution_m));
    if (best_gain >= threshold) return false;
    *why = "saturated: the best reachable view adds " + ShortNumberText(best_gain) + " surface voxels, below " +
           ShortNumberText(threshold) + " (" + ShortNumberText(p.coverage_share) + " of the predicted " +
           ShortNumberText(voxels) + ")";
    return true;
  }

  /* Under a time budget, a view that adds less than kFineShare of an object already viewed
     waits while a frontier goal is left: the objects not found yet score nothing at the
     budget's end. Without a budget the order only moves travel, and refining what is in
     front of the robot saves coming back. */
  bool DefersToFrontiers(double gain, uint32_t views_reached, const ViewCircle& circle,
                         const StrategyContext& c) const override {
    return std::isfinite(c.time_left_s) && views_reached > 0 &&
           gain < kFineShare * PredictedSurfaceVoxels(circle, c.resolution_m);
  }

  void SetDefaults(NbvParameters* p) const override {
    p->num_candidates = 16;   // 22.5 degrees apart: a view within 11 degrees of any direction
    p->views_per_object = kViewsPerObject;
    // Rays 0.375 degrees apart over the default 60-degree field: 3.3 cm apart at the
    // camera's 5 m range, under a 5 cm voxel, so every voxel in view still gets a ray
    // (visible-surface counts voxels, not rays), at a quarter of 320 x 240's cost.
    p->gain_rays_h = 160;
    p->gain_rays_v = 120;
  }

  std::string DefaultMetric() const override { return "visible-surface"; }

  void FrontierStyle(const StrategyContext& c, FrontierParams* f) const override {
    // Where the camera's lower edge meets the floor: nearer floor is not in the image.
    const double angle = std::clamp(0.5 * c.camera.FovVRad() + c.camera.pitch_rad, 0.05, 1.5);
    f->view_distance_m = c.camera.height_m / std::tan(angle) + kFrontierViewMarginM;
    f->cost_aware = true;
  }

  DoneReason EndReason() const override { return DoneReason::kCoverageSaturated; }

 private:
  /* The box's top and four sides, in voxels: what a robot's camera can see of it. */
  static double PredictedSurfaceVoxels(const ViewCircle& circle, double resolution) {
    const Eigen::Vector3d size = (circle.box_max - circle.box_min).cwiseMax(resolution);
    const double area = size.x() * size.y() + 2.0 * (size.x() + size.y()) * size.z();
    return area / (resolution * resolution);
  }
};

}  // namespace

StrategyInfo SavePlusStrategy() {
  // The loop's fields but the absolute gain threshold: saturation is relative here.
  std::vector<std::string> fields = {"parameters.offset_m", "parameters.clearance_m", "parameters.dmax_m",
                                     "parameters.coverage_share"};
  for (const std::string& f : ObjectLoopParameters()) {
    if (f != "parameters.gain_threshold") fields.push_back(f);
  }
  return {"s-ave-plus", "S-AvE+",
          "S-AvE's semantic views on rings out to Dmax, beside the object's sides and along them, re-visited until "
          "each object's visible surface saturates (coverage_share); the views of the three nearest objects ranked by "
          "the share of the object's surface they add per second of travel along the grid path; under a time budget, "
          "small refinements wait for the frontiers and the nearest object not viewed yet competes too; its defaults: "
          "16 candidates per ring, 6 views per object, 160 x 120 gain rays, gain metric visible-surface",
          std::move(fields), [] { return std::make_unique<SavePlus>(); }};
}

}  // namespace save::planner
