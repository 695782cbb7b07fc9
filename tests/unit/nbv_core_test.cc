// The S-AvE and AVE formulas with hand-computed numbers, the gain metrics on a hand-built
// map, and the fast gain against a walk of every ray to the camera's range.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "tests/plugins/example_plugins.h"

#include "server/map/ray_keys.h"
#include "server/session/session_store.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/next_best_view.h"
#include "server/nbv/occlusion_grid.h"
#include "server/nbv/view_geometry.h"
#include "server/ontology/ontology.h"

namespace save::planner {
namespace {

// The default camera: 640 x 480, 60 deg horizontal, 0.6 m high, level.
// f = 320 / tan(30 deg) = 554.256; tan(beta) = tan(alpha_v / 2) = 240 / f = 0.4330127.
ObservedObject Desk() {
  ObservedObject desk;
  desk.box_min = {1.0, -0.9, 0.0};
  desk.box_max = {1.65, -0.6, 0.8};     // 0.65 x 0.3 x 0.8 seen of it so far
  desk.centroid = {1.3, -0.75, 0.4};    // eps
  desk.class_name = "desk";
  return desk;
}

TEST(ViewGeometryTest, AveRadiusAndCentre) {
  // X' = 0.325 + 0.1 + 0.6 = 1.025, Y' = 0.15 + 0.1 + 0.6 = 0.85: R' = sqrt(1.773125) = 1.3315874.
  const ViewCircle c = AveCircle(Desk(), AveParams{});
  EXPECT_NEAR(c.radius_m, 1.3315874, 1e-6);
  EXPECT_NEAR(c.centre.x(), 1.325, 1e-12);   // the observed box's centre
  EXPECT_NEAR(c.centre.y(), -0.75, 1e-12);
  EXPECT_FALSE(c.ontology_used);
}

TEST(ViewGeometryTest, SaveDistanceRadiusAndCentreShiftAway) {
  const TypicalSize desk{1.5, 0.8, 1.1};
  const ViewCircle c = SaveCircle(Desk(), &desk, CameraModel{}, {0.0, 0.0}, AveParams{}, 2.5);
  // Dmin_top = (1.1 - 0.6) / 0.4330127 = 1.1547005, Dmin_bottom = 0.6 / 0.4330127 = 1.3856406,
  // d = min(max(...), 2.5) = 1.3856406; R = d + max(1.5, 0.8) / 2 = 2.1356406.
  EXPECT_NEAR(c.distance_m, 1.3856406, 1e-6);
  EXPECT_NEAR(c.radius_m, 2.1356406, 1e-6);
  // R' = d + max(0.65, 0.3) / 2 = 1.7106406, d' = |eps - sigma| = 1.5008331,
  // l = R - R' + d' = 1.9258331 > d': the centre moves away from the robot along phi by
  // (1.5 - 0.65) / 2 = 0.425 m, the missing half extent: delta = l (1.3, -0.75) / d'.
  EXPECT_NEAR(c.centre.x(), 1.6681289, 1e-6);
  EXPECT_NEAR(c.centre.y(), -0.9623820, 1e-6);
  EXPECT_TRUE(c.ontology_used);
  EXPECT_EQ(c.typical_size, Eigen::Vector3d(1.5, 0.8, 1.1));
  // The gain's box: the corrected 1.5 m square around delta, up to the typical top 1.1 m.
  EXPECT_NEAR(c.box_max.x() - c.box_min.x(), 1.5, 1e-9);
  EXPECT_NEAR(c.box_max.z(), 1.1, 1e-9);
  // AVE's clearance plays no part in S-AvE's centre.
  AveParams wide;
  wide.clearance_m = 2.0;
  const ViewCircle same = SaveCircle(Desk(), &desk, CameraModel{}, {0.0, 0.0}, wide, 2.5);
  EXPECT_NEAR((same.centre - c.centre).norm(), 0.0, 1e-12);
}

TEST(ViewGeometryTest, AFullySeenObjectKeepsItsCentroidWhateverTheDistance) {
  // Seen as large as its class (1.5 x 0.8): R = R' = d + 0.75, l = d': delta = eps, for a
  // low desk (d = 1.3856) and a tall one (d capped at 2.5) alike.
  ObservedObject desk = Desk();
  desk.box_max.x() = desk.box_min.x() + 1.5;
  desk.box_max.y() = desk.box_min.y() + 0.8;
  for (const double top : {1.1, 2.2}) {
    const TypicalSize typical{1.5, 0.8, top};
    const ViewCircle c = SaveCircle(desk, &typical, CameraModel{}, {0.0, 0.0}, AveParams{}, 2.5);
    EXPECT_NEAR(c.centre.x(), 1.3, 1e-9) << top;
    EXPECT_NEAR(c.centre.y(), -0.75, 1e-9) << top;
  }
}

TEST(ViewGeometryTest, SaveDistanceIsCappedAndTiltChangesIt) {
  // A shelf, 2 m tall: Dmin_top = 1.4 / 0.4330127 = 3.2331615 > Dmax = 2.5, so d = 2.5 and
  // R = 2.5 + 0.5 = 3.0.
  ObservedObject shelf;
  shelf.box_min = {1.0, 0.5, 0.0};
  shelf.box_max = {2.4, 1.0, 1.7};
  shelf.centroid = {1.7, 0.75, 0.9};
  shelf.class_name = "shelf";
  const TypicalSize typical{1.0, 0.5, 2.0};
  const ViewCircle c = SaveCircle(shelf, &typical, CameraModel{}, {0.0, 0.0}, AveParams{}, 2.5);
  EXPECT_NEAR(c.distance_m, 2.5, 1e-12);
  // The observed 1.4 m is wider than typical: kept. R = 2.5 + 0.7 = 3.2.
  EXPECT_NEAR(c.radius_m, 3.2, 1e-12);
  // R' = 2.5 + 1.4 / 2 = 3.2 = R: nothing is missing, l = d' = hypot(1.7, 0.75) = 1.8580904:
  // the centre stays at the centroid.
  EXPECT_NEAR(c.centre.norm(), 1.8580904, 1e-6);
  // A camera tilted 0.2 rad up (pitch -0.2): beta + theta = atan(0.4330127) + 0.2.
  CameraModel tilted;
  tilted.pitch_rad = -0.2;
  const ViewCircle t = SaveCircle(shelf, &typical, tilted, {0.0, 0.0}, AveParams{}, 10.0);
  const double tb = std::tan(std::atan(0.4330127) + 0.2);
  EXPECT_NEAR(t.distance_m, (2.0 - 0.6) / tb, 1e-6);
}

TEST(ViewGeometryTest, UnknownClassFallsBackToAveAndSaysSo) {
  ObservedObject couch = Desk();
  couch.class_name = "couch";
  const ViewCircle c = SaveCircle(couch, nullptr, CameraModel{}, {0.0, 0.0}, AveParams{}, 2.5);
  EXPECT_FALSE(c.ontology_used);
  EXPECT_NEAR(c.radius_m, 1.3315874, 1e-6);
  EXPECT_NE(c.note.find("'couch' is not in the ontology"), std::string::npos);
}

TEST(ViewGeometryTest, CandidatesFaceTheCentre) {
  ViewCircle c;
  c.centre = {1.0, 2.0};
  c.radius_m = 2.0;
  const auto views = CandidatesOnCircle(c, 8, CameraModel{}, {0.0});
  ASSERT_EQ(views.size(), 8u);
  EXPECT_NEAR(views[0].x, 3.0, 1e-12);   // +x side first
  EXPECT_NEAR(views[0].y, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(views[0].yaw), 3.14159265, 1e-6);   // looking back along -x
  EXPECT_NEAR(views[2].x, 1.0, 1e-12);   // 90 deg on: the +y side, looking along -y
  EXPECT_NEAR(views[2].yaw, -1.5707963, 1e-6);
  EXPECT_NEAR(views[2].X_WC.translation().z(), 0.6, 1e-12);
  const auto rings = CandidatesOnCircle(c, 4, CameraModel{}, {-0.3, 0.0, 0.3});
  EXPECT_EQ(rings.size(), 12u);
}

TEST(OntologyTest, TheShippedOntologyHasEveryWorldClassButTheCouch) {
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  for (const char* cls : {"shelf", "desk", "corner_desk", "office_chair", "monitor", "books", "drawer", "boxes",
                          "microwave", "coat_rack", "computer", "table", "round_table", "refrigerator", "dining_chair",
                          "chair", "kitchen_cabinet", "stove", "sink", "trashcan", "sofa", "tv", "tv_table"}) {
    EXPECT_NE(ontology.Find(cls), nullptr) << cls;
  }
  EXPECT_EQ(ontology.Find("couch"), nullptr);
  EXPECT_DOUBLE_EQ(ontology.Find("desk")->x_m, 1.5);
  EXPECT_DOUBLE_EQ(ontology.Find("tv")->z_m, 0.65);
}

/* One ray along +x from the centre of voxel (k0, k0, k0) at 10 cm through: two free voxels
   outside the box, then in the box (x keys k0+2 .. k0+5) a free voxel, two unknown and an
   occupied one. */
class GainMetricTest : public ::testing::Test {
 protected:
  GainMetricTest() : map_(0.1, SensorModel{}, NavGridConfig{}) {
    constexpr uint16_t k0 = 32768;
    map_.RestoreVoxel({k0, k0, k0}, -2.0f);
    map_.RestoreVoxel({k0 + 1, k0, k0}, -2.0f);
    map_.RestoreVoxel({k0 + 2, k0, k0}, -2.0f);   // p = 1 - 1 / (1 + e^-2) = 0.1192
    map_.RestoreVoxel({k0 + 5, k0, k0}, 2.0f);    // p = 0.8808
    query_.X_WC.translation() = Eigen::Vector3d(0.05, 0.05, 0.05);
    query_.rays_h = 1;
    query_.rays_v = 1;   // the single ray of a 1 x 1 image: the optical axis
    query_.box_min = {0.2, 0.0, 0.0};
    query_.box_max = {0.59, 0.09, 0.09};
  }
  double Gain(const std::string& metric) const { return ComputeGain(map_, query_, *FindGainMetric(metric)); }
  SemanticMap map_;
  GainQuery query_;
};

TEST_F(GainMetricTest, EachMetricByHand) {
  const double ln2 = std::log(2.0);
  const double pf = 0.11920292, hf = 0.36533;   // H(0.1192) = H(0.8808) = 0.36533 nats
  const double v3 = 1 - pf, v4 = 0.5 * v3, v5 = 0.5 * v4;   // visibilities of the voxels after the free one
  // Unknown voxels by their visibility: 0.8808 + 0.4404.
  EXPECT_NEAR(Gain("unobserved-voxel"), v3 + v4, 1e-6);
  EXPECT_NEAR(Gain("occlusion-aware"), hf + v3 * ln2 + v4 * ln2 + v5 * hf, 1e-5);
  EXPECT_NEAR(Gain("rear-side-voxel"), 1.0, 1e-12);
  EXPECT_NEAR(Gain("rear-side-entropy"), v3 * ln2 + v4 * ln2 + v5 * hf, 1e-5);
  EXPECT_NEAR(Gain("average-entropy"), (hf + 2 * ln2 + hf) / 4, 1e-5);
  // Only the unknown voxel next to the occupied one counts, by its visibility.
  EXPECT_NEAR(Gain("proximity-count"), v4, 1e-6);
  // Its one ray meets a free voxel first: neither an occupied nor an occlusion-plane ray.
  EXPECT_NEAR(Gain("area-factor"), 0.0, 1e-12);
  // The docs' example metric (tests/plugins), not registered: its one ray meets the box.
  EXPECT_EQ(ComputeGain(map_, query_, testing::RaysInBoxGain()), 1.0);
  query_.box_min.y() = 0.3;   // the box beside the ray
  query_.box_max.y() = 0.4;
  EXPECT_EQ(ComputeGain(map_, query_, testing::RaysInBoxGain()), 0.0);
}

TEST(AreaFactorTest, PeaksAtAlphaAndVanishesAtTheEnds) {
  EXPECT_NEAR(AreaFactor(0.0, 0.2), 0.0, 1e-12);
  EXPECT_NEAR(AreaFactor(0.2, 0.2), 1.0, 1e-12);
  EXPECT_NEAR(AreaFactor(1.0, 0.2), 0.0, 1e-12);
  // -2/0.008 * 0.001 + 3/0.04 * 0.01 = -0.25 + 0.75.
  EXPECT_NEAR(AreaFactor(0.1, 0.2), 0.5, 1e-12);
  EXPECT_NEAR(AreaFactor(0.8, 0.8), 1.0, 1e-12);
}

TEST(VisibleSurfaceGainTest, CountsTheUnknownVoxelsTheRaysMeetFirst) {
  // An unknown box 10 x 4 x 4 voxels, 1 m ahead of a level camera 0.6 m up; every ray meets
  // its front layer first, and rays 1.8 cm apart reach all 4 x 4 of its voxels.
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  GainQuery q;
  q.X_WC.translation() = Eigen::Vector3d(0.0, 0.0, 0.6);
  q.rays_h = 64;
  q.rays_v = 48;
  q.box_min = {1.01, -0.09, 0.51};
  q.box_max = {1.49, 0.09, 0.69};
  const GainMetricInfo& surface = *FindGainMetric("visible-surface");
  EXPECT_EQ(ComputeGain(map, q, surface), 16.0);
  // The front layer seen free: the rays go on to the next one, 16 again.
  KeyMath keys(0.05);
  const auto key = [&](double x, double y, double z) {
    VoxelKey k;
    keys.ToKey(float(x), float(y), float(z), &k);
    return k;
  };
  for (double y = -0.075; y < 0.1; y += 0.05) {
    for (double z = 0.525; z < 0.7; z += 0.05) map.RestoreVoxel(key(1.025, y, z), -1.0f);
  }
  EXPECT_EQ(ComputeGain(map, q, surface), 16.0);
  // One voxel of the second layer occupied: the rays into it reveal nothing, 15.
  const VoxelKey occupied = key(1.075, 0.025, 0.625);   // x [1.05, 1.10), z [0.60, 0.65)
  map.RestoreVoxel(occupied, 2.0f);
  EXPECT_EQ(ComputeGain(map, q, surface), 15.0);
  // Its hits all in its top 5 mm (a board's underside at 0.645 m): the rays that cross it
  // lower, the camera's level ones, go on to the voxel behind it, 16. The paper's metric
  // still stops at the voxel.
  LabelVotes votes;
  votes.Add(3, 10);
  votes.hits = HitBox{{1.05f, 0.0f, 0.645f}, {1.10f, 0.05f, 0.65f}};
  map.RestoreVotes(occupied, votes);
  EXPECT_EQ(ComputeGain(map, q, surface), 16.0);
  const GainMetricInfo& paper = *FindGainMetric("unobserved-voxel");
  EXPECT_TRUE(surface.passes_beside_hits);
  EXPECT_FALSE(paper.passes_beside_hits);
  // Hits over its whole height (a face across it): no ray passes, 15 again.
  votes.hits.Add(HitBox{{1.05f, 0.0f, 0.60f}, {1.10f, 0.05f, 0.60f}});
  map.RestoreVotes(occupied, votes);
  EXPECT_EQ(ComputeGain(map, q, surface), 15.0);
}

TEST(VisibleSurfaceGainTest, ARayPassesAnOccupiedVoxelBesideTheBoxOfItsHits) {
  // The voxel x [0.50, 0.55), y [0, 0.05), z [0.70, 0.75), its hits on the plane z = 0.727
  // (a desk top's underside) over x [0.51, 0.54].
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  KeyMath keys(0.05);
  VoxelKey k;
  keys.ToKey(0.525f, 0.025f, 0.725f, &k);
  map.RestoreVoxel(k, 2.0f);
  const Eigen::Vector3d origin(0.0, 0.025, 0.70);
  const auto along = [](double dx, double dz) { return Eigen::Vector3d(dx, 0.0, dz).normalized(); };
  // Without a recorded box the voxel is all surface.
  EXPECT_FALSE(PassesBesideHits(map, origin, along(1.0, 0.02), k));
  LabelVotes votes;
  votes.Add(1, 4);
  votes.hits = HitBox{{0.51f, 0.0f, 0.727f}, {0.54f, 0.05f, 0.727f}};
  map.RestoreVotes(k, votes);
  // Rising 2 cm a metre, the ray crosses the voxel at z 0.710-0.711: below 0.727 - 0.002.
  EXPECT_TRUE(PassesBesideHits(map, origin, along(1.0, 0.02), k));
  // Rising 5 cm a metre, it is at z 0.7255-0.727 over x 0.51-0.54: within the margin.
  EXPECT_FALSE(PassesBesideHits(map, origin, along(1.0, 0.05), k));
  // Rising 4.7 cm a metre it leaves the grown box's x range (0.542) at z 0.7255 and enters
  // its z range (0.725) at x 0.532: it meets it.
  EXPECT_FALSE(PassesBesideHits(map, origin, along(1.0, 0.047), k));
  // Rising 3.8 cm a metre it reaches z 0.725 only at x = 0.658, past the voxel: it passes.
  EXPECT_TRUE(PassesBesideHits(map, origin, along(1.0, 0.038), k));
  // Straight up through the voxel at x = 0.505, beside the box's x range [0.508, 0.542].
  EXPECT_TRUE(PassesBesideHits(map, {0.505, 0.025, 0.0}, {0.0, 0.0, 1.0}, k));
  EXPECT_FALSE(PassesBesideHits(map, {0.52, 0.025, 0.0}, {0.0, 0.0, 1.0}, k));
}

/* The gain of a query by the metric's scorer on a walk of every ray to the camera's range:
   no box culling, no skip, no early end. */
static double ReferenceGain(const SemanticMap& map, const GainQuery& q, const GainMetricInfo& m) {
  const std::unique_ptr<RayScorer> reference = m.make(map, q);
  const GainRays& rays = reference->rays();
  const Eigen::Vector3f origin = rays.origin.cast<float>();
  for (const Eigen::Vector3d& d : rays.directions) {
    const Eigen::Vector3f end = rays.RayEnd(d);
    ForEachRayKey(map.keys(), origin.x(), origin.y(), origin.z(), end.x(), end.y(), end.z(), [&](const VoxelKey& k) {
      const float log_odds = map.LogOdds(k);
      return reference->Visit(k, m.passes_beside_hits ? LogOddsBesideHits(map, rays.origin, d, k, log_odds) : log_odds);
    });
    reference->EndRay();
  }
  return reference->Result();
}

TEST(GainReferenceTest, TheFastGainEqualsAWalkOfEveryRay) {
  // A hand-built scene: a 1 m block of unknown voxels behind a wall of free and occupied ones.
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  KeyMath keys(0.05);
  for (double x = 1.0; x < 3.0; x += 0.05) {
    for (double y = -1.0; y < 1.0; y += 0.05) {
      for (double z = 0.0; z < 1.5; z += 0.05) {
        VoxelKey k;
        keys.ToKey(float(x + 0.025), float(y + 0.025), float(z + 0.025), &k);
        const bool wall = x < 1.05 && std::fmod(std::abs(y) + 10.0, 0.4) < 0.2;
        if (x < 2.0 || wall) map.RestoreVoxel(k, wall ? 2.0f : -1.0f);
      }
    }
  }
  GainQuery q;
  q.X_WC.translation() = Eigen::Vector3d(-0.5, 0.1, 0.6);
  q.X_WC.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  q.rays_h = 64;
  q.rays_v = 48;
  q.box_min = {1.8, -0.6, 0.0};
  q.box_max = {2.6, 0.6, 1.2};
  const GainMetricInfo& surface = *FindGainMetric("visible-surface");
  const double without_boxes = ComputeGain(map, q, surface);
  // The wall voxels' hits in their lower 3 cm, so that visible-surface's rays pass the
  // upper part of each (PassesBesideHits), and the walks must agree on which.
  for (double y = -1.0; y < 1.0; y += 0.05) {
    for (double z = 0.0; z < 1.5; z += 0.05) {
      if (std::fmod(std::abs(y) + 10.0, 0.4) >= 0.2) continue;
      VoxelKey k;
      keys.ToKey(float(1.025), float(y + 0.025), float(z + 0.025), &k);
      LabelVotes votes;
      votes.Add(0, 3);
      votes.hits = HitBox{{1.0f, float(y), float(z)}, {1.05f, float(y + 0.05), float(z + 0.03)}};
      map.RestoreVotes(k, votes);
    }
  }
  EXPECT_GT(ComputeGain(map, q, surface), without_boxes);
  // Every registered metric, through the interface a walk made elsewhere uses.
  ASSERT_EQ(GainMetrics().Names(), "unobserved-voxel, average-entropy, occlusion-aware, rear-side-voxel, "
                                   "rear-side-entropy, proximity-count, area-factor, visible-surface");
  const OcclusionGrid occluders(map);
  for (const GainMetricInfo* m : GainMetrics().All()) {
    const double reference = ReferenceGain(map, q, *m);
    EXPECT_EQ(ComputeGain(map, q, *m), reference) << m->name;
    // Skipping the clear stretches before the box changes nothing either.
    GainQuery skipping = q;
    skipping.occluders = &occluders;
    EXPECT_EQ(ComputeGain(map, skipping, *m), reference) << m->name;
    // Nor from a camera in the free space just before the box, within a voxel of its
    // face (the box's keys start at 1.75 m), on it, or inside it: there the stretch before
    // the box is short or none.
    for (const double x : {1.60, 1.70, 1.72, 1.74, 1.75, 1.76, 1.80, 1.95}) {
      GainQuery near = skipping;
      near.X_WC.translation().x() = x;
      EXPECT_EQ(ComputeGain(map, near, *m), ReferenceGain(map, near, *m)) << m->name << " from x = " << x;
    }
    // Nor walking the rays in chunks on several threads: the voxels are scored in ray
    // order, here 3,072 rays in two chunks, and 19,200 in ten.
    for (const unsigned threads : {2u, 3u}) {
      GainQuery threaded = skipping;
      threaded.threads = threads;
      EXPECT_EQ(ComputeGain(map, threaded, *m), reference) << m->name << " on " << threads;
      GainQuery finer = threaded;
      finer.rays_h = 160;
      finer.rays_v = 120;
      GainQuery alone = finer;
      alone.threads = 1;
      EXPECT_EQ(ComputeGain(map, finer, *m), ComputeGain(map, alone, *m)) << m->name << " on " << threads;
    }
    // Nor a ray count the walk's groups of four do not divide: 63 x 49 = 3,087 rays, the
    // last group of three, in chunks of 2,048 and 1,039 on two threads, from inside the
    // box, so that the image's last rays score too.
    GainQuery odd = skipping;
    odd.X_WC.translation().x() = 1.95;
    odd.rays_h = 63;
    odd.rays_v = 49;
    const double odd_reference = ReferenceGain(map, odd, *m);
    EXPECT_EQ(ComputeGain(map, odd, *m), odd_reference) << m->name;
    odd.threads = 2;
    EXPECT_EQ(ComputeGain(map, odd, *m), odd_reference) << m->name << " on 2";
  }
  EXPECT_GT(ComputeGain(map, q, *FindGainMetric("unobserved-voxel")), 100.0);
}

TEST(RayKeysTest, AWalkThatSkipsVisitsTheFullWalksVoxelsFromWhereItStarts) {
  const KeyMath keys(0.05);
  std::mt19937_64 random(23);
  std::uniform_real_distribution<float> coord(-4.0f, 4.0f);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const float o[3] = {coord(random), coord(random), 0.5f + 0.25f * coord(random)};
    const float e[3] = {coord(random), coord(random), 0.5f + 0.25f * coord(random)};
    std::vector<VoxelKey> full, skipped;
    ForEachRayKey(keys, o[0], o[1], o[2], e[0], e[1], e[2], [&](const VoxelKey& k) { full.push_back(k); });
    const double length = std::sqrt(double((e[0] - o[0]) * (e[0] - o[0]) + (e[1] - o[1]) * (e[1] - o[1]) +
                                           (e[2] - o[2]) * (e[2] - o[2])));
    const double skip = unit(random) * length;
    ForEachRayKey(keys, o[0], o[1], o[2], e[0], e[1], e[2], [&](const VoxelKey& k) { skipped.push_back(k); }, skip);
    // The skipped walk's voxels are a tail of the full walk's, and it left out the
    // voxels before the skip: at most the ones entered within the first `skip` metres.
    ASSERT_LE(skipped.size(), full.size());
    ASSERT_TRUE(std::equal(skipped.begin(), skipped.end(), full.end() - static_cast<std::ptrdiff_t>(skipped.size())))
        << i << " skip " << skip << " of " << length;
    if (skip > 0.0 && skip < length - 1.7321 * 0.05) {
      EXPECT_LT(skipped.size(), full.size()) << i;
    }
  }
}

/* The gain walk skips the clear starts of four rays at once: each ray's state after
   SkipRayStarts is SkipRayStart's to the bit, whatever else is in the group (rays with
   nothing to skip, rays that do not walk, empty slots, rays along an axis, origins on
   voxel boundaries, skips that a sum meets exactly). */
TEST(RayKeysTest, SkippingFourRaysAtOnceGivesEachTheStateSkippingItAloneDoes) {
  const KeyMath keys(0.05);
  std::mt19937_64 random(29);
  std::uniform_real_distribution<float> coord(-4.0f, 4.0f);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto same = [](const RayDda& a, const RayDda& b) {
    for (int i = 0; i < 3; ++i) {
      if (a.current[i] != b.current[i] || std::memcmp(&a.t_max[i], &b.t_max[i], sizeof(double)) != 0) return false;
    }
    return true;
  };
  size_t crossings = 0;
  for (int group = 0; group < 20000; ++group) {
    RayDda alone[4], together[4];
    RayDda* slots[4];
    for (int j = 0; j < 4; ++j) {
      float o[3] = {coord(random), coord(random), 0.5f + 0.25f * coord(random)};
      float e[3] = {coord(random), coord(random), 0.5f + 0.25f * coord(random)};
      const int kind = static_cast<int>(random() % 8);
      if (kind == 0) {
        for (float& c : o) c = std::round(c / 0.05f) * 0.05f;   // on voxel boundaries
      }
      if (kind == 1) e[1] = o[1], e[2] = o[2];                  // along x
      if (kind == 2) e[0] = o[0] + 0.01f, e[1] = o[1], e[2] = o[2];   // origin and end in one voxel, or next to it
      const double length = std::sqrt(double((e[0] - o[0]) * (e[0] - o[0]) + (e[1] - o[1]) * (e[1] - o[1]) +
                                             (e[2] - o[2]) * (e[2] - o[2])));
      const double skip = kind == 3 ? 0.0 : kind == 4 ? -1.0 : unit(random) * length;
      ASSERT_TRUE(StartRayDda(keys, o[0], o[1], o[2], e[0], e[1], e[2], skip, &alone[j]));
      if (kind == 6 && alone[j].walks && alone[j].step[0] != 0) {
        // A skip that one of the sums meets exactly: the crossing there is not skipped.
        double t = alone[j].t_max[0];
        for (int k = 0; k < 3; ++k) t += alone[j].t_delta[0];
        alone[j].skip = t;
      }
      together[j] = alone[j];
      slots[j] = kind == 5 ? nullptr : &together[j];
      if (kind != 5) SkipRayStart(&alone[j]);
    }
    SkipRayStarts(slots);
    for (int j = 0; j < 4; ++j) {
      ASSERT_TRUE(same(alone[j], together[j])) << "group " << group << " ray " << j;
      const int start[3] = {alone[j].origin_key.x, alone[j].origin_key.y, alone[j].origin_key.z};
      for (int i = 0; i < 3; ++i) crossings += static_cast<size_t>(std::abs(alone[j].current[i] - start[i]));
    }
  }
  EXPECT_GT(crossings, 100000u);   // the skips are not all empty
}

TEST(OcclusionGridTest, ASegmentIsClearUpToHalfASpacingPastTheLastClearSample) {
  // One occupied voxel at x 1.00-1.05, y and z 0-0.05 m. Grown by two voxels it spans x
  // 0.90-1.15 and y, z -0.10-0.15, so the 10 cm cells x 0.9-1.2, y and z -0.1-0.2 are set.
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  VoxelKey k;
  ASSERT_TRUE(map.keys().ToKey(1.025f, 0.025f, 0.025f, &k));
  map.RestoreVoxel(k, 2.0f);
  map.FinishRestore(0);
  const OcclusionGrid grid(map);
  const Eigen::Vector3d x(1, 0, 0);
  // From x = 0.01 the samples fall 0.19 m apart, at 0.01, 0.20, 0.39, 0.58, 0.77 and 0.96;
  // the last is in a set cell, so the segment is clear up to half a spacing past 0.77:
  // 4.5 x 0.19 = 0.855 m along it.
  EXPECT_NEAR(grid.ClearUntil({0.01, 0.01, 0.01}, x, 2.0), 0.855, 1e-12);
  // Ending at 0.51 m (samples 0.01, 0.20, 0.39, 0.51): all clear.
  EXPECT_DOUBLE_EQ(grid.ClearUntil({0.01, 0.01, 0.01}, x, 0.5), 0.5);
  // Starting in a set cell: nothing is known clear.
  EXPECT_DOUBLE_EQ(grid.ClearUntil({0.91, 0.01, 0.01}, x, 2.0), 0.0);
  // Passing 16 cm above the voxel's top (in the cells above the set ones): clear all the way.
  EXPECT_DOUBLE_EQ(grid.ClearUntil({0.01, 0.01, 0.21}, x, 2.0), 2.0);
  // 14 cm above it, within two voxels and a cell: in the set cells.
  EXPECT_NEAR(grid.ClearUntil({0.01, 0.01, 0.19}, x, 2.0), 0.855, 1e-12);
  // Diagonally down toward it from (0.5, 0.5, 0.5): the sample 0.76 m along, at x 0.939,
  // y and z 0.061, is the first in a set cell (0.57 m along: x 0.829), so clear to 0.665.
  const Eigen::Vector3d down = Eigen::Vector3d(1, -1, -1).normalized();
  EXPECT_NEAR(grid.ClearUntil({0.5, 0.5, 0.5}, down, 2.0), 0.665, 1e-12);
  // Away from it: clear to the end.
  EXPECT_DOUBLE_EQ(grid.ClearUntil({0.5, 0.5, 0.5}, -down, 4.0), 4.0);

  // A second occupied voxel 1.4 km off: the cells' box, 10,000 x 10,000 x 3 of them, would
  // pass the grid's 32 Mi, so there is no grid and nothing is known clear.
  ASSERT_TRUE(map.keys().ToKey(-1000.0f, -1000.0f, 0.025f, &k));
  map.RestoreVoxel(k, 2.0f);
  map.FinishRestore(0);
  const OcclusionGrid wide(map);
  EXPECT_DOUBLE_EQ(wide.ClearUntil({0.01, 0.01, 0.21}, x, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(wide.ClearUntil({0.5, 0.5, 0.5}, -down, 4.0), 0.0);
}

/* The property the gain walk relies on: no voxel the full walk of a ray enters before the
   clear distance is occupied. Random occupied clusters and a floor, rays from random
   origins (some on voxel and cell boundaries, some along the axes and the diagonals). */
TEST(OcclusionGridTest, NoVoxelAWalkEntersBeforeTheClearDistanceIsOccupied) {
  const double res = 0.05;
  SemanticMap map(res, SensorModel{}, NavGridConfig{});
  std::mt19937_64 random(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto occupy = [&](double x, double y, double z) {
    VoxelKey k;
    ASSERT_TRUE(map.keys().ToKey(float(x), float(y), float(z), &k));
    map.RestoreVoxel(k, 2.0f);
  };
  for (double x = -3.0; x < 3.0; x += res) {
    for (double y = -3.0; y < 3.0; y += res) occupy(x + 0.025, y + 0.025, 0.025);   // the floor
  }
  for (int cluster = 0; cluster < 40; ++cluster) {
    const double cx = -2.5 + 5.0 * unit(random), cy = -2.5 + 5.0 * unit(random), cz = 0.1 + 1.8 * unit(random);
    for (int v = 0; v < 12; ++v) occupy(cx + 0.3 * unit(random), cy + 0.3 * unit(random), cz + 0.3 * unit(random));
  }
  map.FinishRestore(0);
  const OcclusionGrid grid(map);
  size_t skipped_voxels = 0;
  for (int i = 0; i < 60000; ++i) {
    Eigen::Vector3d o(-2.8 + 5.6 * unit(random), -2.8 + 5.6 * unit(random), 0.1 + 2.0 * unit(random));
    if (i % 4 == 0) o = (o / 0.1).array().round().matrix() * 0.1;   // on cell (and voxel) boundaries
    Eigen::Vector3d d(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
    if (i % 7 == 0) d = Eigen::Vector3d(i % 3 == 0, i % 3 == 1, i % 3 == 2) * (i % 2 ? 1.0 : -1.0);
    if (i % 11 == 0) d = Eigen::Vector3d(1.0, i % 2 ? 1.0 : -1.0, -1.0);
    d.normalize();
    const double length = 4.0;
    const double clear = grid.ClearUntil(o, d, length);
    const Eigen::Vector3f origin = o.cast<float>(), end = (o + length * d).cast<float>();
    // The full walk, and the walk that skips what it enters before `clear`: a tail of the
    // full one (RayKeysTest), so the voxels left out are the full walk's first ones.
    std::vector<VoxelKey> full, rest;
    ForEachRayKey(map.keys(), origin.x(), origin.y(), origin.z(), end.x(), end.y(), end.z(),
                  [&](const VoxelKey& k) { full.push_back(k); });
    ForEachRayKey(map.keys(), origin.x(), origin.y(), origin.z(), end.x(), end.y(), end.z(),
                  [&](const VoxelKey& k) { rest.push_back(k); }, clear);
    ASSERT_LE(rest.size(), full.size());
    const size_t left_out = full.size() - rest.size();
    for (size_t v = 0; v < left_out; ++v) {
      ASSERT_NE(map.State(full[v]), VoxelState::kOccupied)
          << "ray " << i << " from " << o.transpose() << " along " << d.transpose() << ": voxel " << v << " of " << left_out
          << " left out before " << clear << " m is occupied";
    }
    skipped_voxels += left_out;
  }
  EXPECT_GT(skipped_voxels, 500000u);   // the skips are not all empty
}

/* A crate seen from 2 m, and no floor at all: every AVE candidate around it stands on
   floor nobody has seen, and the object is processed as unreachable, saying so. */
TEST(NextBestViewTest, AnObjectWithoutReachableViewsSaysHowItsCandidatesFailed) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  LabelledCloud cloud;
  cloud.frame_id = "camera";
  cloud.p_WS = {0.0, 0.0, 0.6};
  for (double y = -0.2; y <= 0.2; y += 0.01) {
    for (double z = 0.3; z <= 0.7; z += 0.01) {
      cloud.xyz_W.insert(cloud.xyz_W.end(), {2.0f, static_cast<float>(y), static_cast<float>(z)});
      cloud.instance_ids.push_back(1);
    }
  }
  cloud.classes[1] = "boxes";
  IntegrationResult result;
  std::string error;
  size_t bad = 0;
  ASSERT_TRUE(map.Integrate(cloud, &result, &error, &bad)) << error;
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  ExplorationState state;
  NbvRequest request;
  request.strategy = FindStrategy("ave");
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  const NbvDecision decision = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &state, request);
  ASSERT_TRUE(state.objects.count(1));
  EXPECT_TRUE(state.objects[1].processed);
  EXPECT_EQ(state.objects[1].reason, "unreachable: none of its 8 candidates can be reached (8 on unseen floor)");
  EXPECT_EQ(decision.target_id, 0u);
}

/* The face of an axis-aligned box of `id`, seen from `camera`: points every centimetre on
   the face whose outward normal is `normal` (+-x or +-y). */
LabelledCloud FaceCloud(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector2d& normal,
                        const Eigen::Vector3d& camera, uint32_t id) {
  LabelledCloud cloud;
  cloud.frame_id = "camera";
  cloud.p_WS = camera;
  const bool along_y = normal.x() != 0;   // an x face spans y, a y face spans x
  const double fixed = along_y ? (normal.x() > 0 ? hi.x() : lo.x()) : (normal.y() > 0 ? hi.y() : lo.y());
  const double a0 = along_y ? lo.y() : lo.x(), a1 = along_y ? hi.y() : hi.x();
  for (double a = a0; a <= a1 + 1e-9; a += 0.01) {
    for (double z = lo.z(); z <= hi.z() + 1e-9; z += 0.01) {
      const double x = along_y ? fixed : a, y = along_y ? a : fixed;
      cloud.xyz_W.insert(cloud.xyz_W.end(), {float(x), float(y), float(z)});
      cloud.instance_ids.push_back(id);
    }
  }
  cloud.classes[id] = "boxes";
  return cloud;
}

/* A map whose floor z = 0 has been seen free from x = x_lo to x_hi voxels (y -3 to 3 m). */
void RestoreSeenFloor(SemanticMap* map, int x_lo, int x_hi) {
  const uint16_t k0 = 32768;
  for (int x = x_lo; x <= x_hi; ++x) {
    for (int y = -60; y <= 60; ++y) map->RestoreVoxel({uint16_t(k0 + x), uint16_t(k0 + y), k0}, 2.0f);
  }
  map->FinishRestore(0);
}

/* The four sides of crate `id` in [lo, hi], each seen from 1.2 m off the crate's centre
   along its normal, 0.6 m up; the error of the first capture that fails, else "". */
std::string SeeAllFourSides(SemanticMap* map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, uint32_t id) {
  const Eigen::Vector2d centre = 0.5 * (lo + hi).head<2>();
  IntegrationResult result;
  std::string error;
  size_t bad = 0;
  for (const Eigen::Vector2d& normal : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                       Eigen::Vector2d(0, -1)}) {
    const Eigen::Vector2d camera = centre + 1.2 * normal;
    if (!map->Integrate(FaceCloud(lo, hi, normal, {camera.x(), camera.y(), 0.6}, id), &result, &error, &bad)) return error;
  }
  return "";
}

/* An s-ave-plus request with its defaults, the robot at the origin facing +x, a minute to answer. */
NbvRequest SavePlusRequest() {
  NbvRequest request;
  request.strategy = FindStrategy("s-ave-plus");
  request.metric = FindGainMetric("visible-surface");
  request.strategy->SetDefaults(&request.parameters);
  request.robot = {0.0, 0.0, 0.0};
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  return request;
}

/* s-ave-plus weighs the three nearest objects: crate 1, 1.2 m behind the robot and seen on
   all four sides, has less left to show per second of travel than crate 2, 1.8 m ahead and
   seen from the front only. The answer views crate 2, the nearest stays open, and the
   answer is the candidate of best utility of the two (each one's own best, asked for
   alone). The paper's strategies, weighing one, answer the nearest. */
TEST(NextBestViewTest, SavePlusAnswersTheBestViewOfTheNearestThreeAndJudgesTheNearestOnly) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  RestoreSeenFloor(&map, -60, 100);
  const Eigen::Vector3d a_lo(-1.4, -0.2, 0.05), a_hi(-1.0, 0.2, 0.4), b_lo(1.8, -0.2, 0.05), b_hi(2.2, 0.2, 0.4);
  ASSERT_EQ(SeeAllFourSides(&map, a_lo, a_hi, 1), "");
  IntegrationResult result;
  std::string error;
  size_t bad = 0;
  ASSERT_TRUE(map.Integrate(FaceCloud(b_lo, b_hi, {-1, 0}, {0.0, 0.0, 0.6}, 2), &result, &error, &bad)) << error;
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  NbvRequest request = SavePlusRequest();
  // Each crate alone: its best reachable candidate's utility.
  double best[3] = {0, 0, 0};
  for (const uint32_t id : {1u, 2u}) {
    ExplorationState alone;
    request.target_id = id;
    const NbvDecision d = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &alone, request);
    ASSERT_EQ(d.target_id, id) << d.done_detail;
    best[id] = d.candidates.front().utility;
    EXPECT_EQ(d.candidates.front().reach, Reach::kReachable);
  }
  ASSERT_GT(best[2], best[1]);   // the geometry above is meant to make it so
  request.target_id = 0;
  ExplorationState state;
  const NbvDecision d = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &state, request);
  EXPECT_EQ(d.target_id, 2u) << d.done_detail;
  EXPECT_DOUBLE_EQ(d.candidates.front().utility, best[2]);
  EXPECT_FALSE(state.objects[1].processed);   // open, merely outranked
  request.strategy = FindStrategy("s-ave");
  request.metric = FindGainMetric("");
  request.parameters = NbvParameters();
  request.parameters.gain_threshold = 1.0;   // whatever crate 1 has left is worth a view
  ExplorationState paper;
  EXPECT_EQ(DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &paper, request).target_id, 1u);
}

/* Under a time budget s-ave-plus also weighs the nearest object not viewed yet: crates 1-3,
   1.2 m behind, left and right of the robot, each seen on all four sides and viewed once,
   are its three nearest; crate 4, 2.4 m ahead, is seen from the front only. Without a
   budget the answer views one of the three; with 300 s left it is crate 4's best view,
   which has the best utility of the four (each one's own best, asked for alone). An
   object without a view whose views all fail gives way to the next without one. */
TEST(NextBestViewTest, SavePlusUnderABudgetAlsoWeighsTheNearestObjectNotViewedYet) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  RestoreSeenFloor(&map, -60, 100);
  ASSERT_EQ(SeeAllFourSides(&map, {-1.4, -0.2, 0.05}, {-1.0, 0.2, 0.4}, 1), "");
  ASSERT_EQ(SeeAllFourSides(&map, {-0.2, 1.0, 0.05}, {0.2, 1.4, 0.4}, 2), "");
  ASSERT_EQ(SeeAllFourSides(&map, {-0.2, -1.4, 0.05}, {0.2, -1.0, 0.4}, 3), "");
  IntegrationResult result;
  std::string error;
  size_t bad = 0;
  ASSERT_TRUE(map.Integrate(FaceCloud({2.2, -0.2, 0.05}, {2.6, 0.2, 0.4}, {-1, 0}, {0.0, 0.0, 0.6}, 4), &result, &error,
                            &bad))
      << error;
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  NbvRequest request = SavePlusRequest();
  request.budget.max_sim_time_s = 300.0;
  const auto viewed_three = [] {
    ExplorationState state;
    for (const uint32_t id : {1u, 2u, 3u}) state.objects[id].views_reached = 1;
    return state;
  };
  double best[5] = {0, 0, 0, 0, 0};
  for (const uint32_t id : {1u, 2u, 3u, 4u}) {
    ExplorationState alone = viewed_three();
    request.target_id = id;
    const NbvDecision d = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &alone, request);
    ASSERT_EQ(d.target_id, id) << d.done_detail;
    best[id] = d.candidates.front().utility;
  }
  // The geometry above is meant to make it so.
  for (const uint32_t id : {1u, 2u, 3u}) ASSERT_GT(best[4], best[id]) << id;
  request.target_id = 0;
  ExplorationState budgeted = viewed_three();
  const NbvDecision d = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &budgeted, request);
  EXPECT_EQ(d.target_id, 4u) << d.done_detail;
  EXPECT_FALSE(d.frontier_goal);
  EXPECT_DOUBLE_EQ(d.candidates.front().utility, best[4]);
  for (const uint32_t id : {1u, 2u, 3u}) EXPECT_FALSE(budgeted.objects[id].processed) << id;
  request.budget = {};
  ExplorationState unbudgeted = viewed_three();
  const NbvDecision near = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &unbudgeted, request);
  EXPECT_TRUE(near.target_id >= 1u && near.target_id <= 3u) << near.target_id << " " << near.done_detail;

  // Crate 5, 2.3 m off to the left, seen from the front only, is now the nearest without a
  // view. Once every one of its views has failed before, it has nothing to offer, and crate
  // 4 is weighed in its place.
  ASSERT_TRUE(map.Integrate(FaceCloud({1.3, 1.5, 0.05}, {1.7, 1.9, 0.4}, {-1, 0}, {0.0, 0.0, 0.6}, 5), &result, &error,
                            &bad))
      << error;
  request.budget.max_sim_time_s = 300.0;
  ExplorationState failed = viewed_three();
  request.target_id = 5;
  const NbvDecision of_five = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &failed, request);
  ASSERT_EQ(of_five.target_id, 5u) << of_five.done_detail;
  for (const ScoredCandidate& c : of_five.candidates) {
    failed.objects[5].failed_goals.push_back({c.view.x, c.view.y, c.view.yaw});
  }
  request.target_id = 0;
  const NbvDecision past_five = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &failed, request);
  EXPECT_EQ(past_five.target_id, 4u) << past_five.done_detail;
  EXPECT_FALSE(failed.objects[5].processed);   // not the nearest: not judged
}

/* s-ave-plus judges an object saturated only once it has had a view of its own: crate 1
   seen on all four sides from 1.2 m, with so high a coverage_share that what is left of it
   is below its threshold, is viewed first; with one reached view the same map leaves it
   processed as saturated. */
TEST(NextBestViewTest, SavePlusGivesAnObjectAViewOfItsOwnBeforeItSaturates) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  RestoreSeenFloor(&map, -80, 40);
  ASSERT_EQ(SeeAllFourSides(&map, {-1.4, -0.2, 0.05}, {-1.0, 0.2, 0.4}, 1), "");
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  NbvRequest request = SavePlusRequest();
  request.parameters.coverage_share = 1.0;   // the whole predicted surface: nothing left reaches it
  ExplorationState state;
  const NbvDecision first = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &state, request);
  ASSERT_EQ(first.target_id, 1u) << first.done_detail;
  EXPECT_GT(first.candidates.front().gain, 0.0);
  EXPECT_FALSE(state.objects[1].processed);
  ExplorationState viewed;
  viewed.objects[1].views_reached = 1;
  const NbvDecision second = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &viewed, request);
  EXPECT_EQ(second.target_id, 0u);
  EXPECT_TRUE(viewed.objects[1].processed);
  EXPECT_EQ(viewed.objects[1].reason.rfind("saturated: the best reachable view adds ", 0), 0u) << viewed.objects[1].reason;
}

/* A strategy that would rather explore before any view of an object it has viewed (AVE's
   views otherwise), for the decision's side of Strategy::DefersToFrontiers. */
class DefersRevisits final : public Strategy {
 public:
  bool DefersToFrontiers(double, uint32_t views_reached, const ViewCircle&, const StrategyContext&) const override {
    return views_reached > 0;
  }
};

/* When the strategy defers the best view, the decision answers a frontier goal if one is
   reachable (the seen floor ends 2 m ahead: frontiers there); the object stays open. An
   object's first view is not deferred. s-ave-plus's own rule (under a budget, under 5 % of the object) is
   SavePlusTest.UnderABudgetASmallRefinementWaitsForTheFrontiers. */
TEST(NextBestViewTest, AViewTheStrategyDefersWaitsForAReachableFrontier) {
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  RestoreSeenFloor(&map, -80, 40);
  ASSERT_EQ(SeeAllFourSides(&map, {-1.4, -0.2, 0.05}, {-1.0, 0.2, 0.4}, 1), "");
  const Ontology ontology = Ontology::Load(std::string(SAVE_ONTOLOGY_FILE));
  const DefersRevisits strategy;
  NbvRequest request;
  request.strategy = &strategy;
  request.metric = FindGainMetric("visible-surface");
  request.parameters.gain_threshold = 1.0;   // not saturated
  request.robot = {0.0, 0.0, 0.0};
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  ExplorationState first;
  const NbvDecision own = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &first, request);
  EXPECT_EQ(own.target_id, 1u) << own.done_detail;
  EXPECT_FALSE(own.frontier_goal);
  ExplorationState viewed;
  viewed.objects[1].views_reached = 1;
  const NbvDecision explore = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &viewed, request);
  EXPECT_TRUE(explore.frontier_goal) << explore.done_detail;
  EXPECT_EQ(explore.target_id, 0u);
  EXPECT_FALSE(viewed.objects[1].processed);
  // A budget with 300 s left leaves time for the drive; one with 10 s does not (the
  // frontiers start 2 m ahead: at 0.12 m/s over 16 s, more than half of 10 s), and the
  // view is answered after all.
  const auto viewed_once = [] {
    ExplorationState state;
    state.objects[1].views_reached = 1;
    return state;
  };
  ExplorationState with_time = viewed_once(), late_state = viewed_once();
  request.budget.max_sim_time_s = 300.0;
  EXPECT_TRUE(DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &with_time, request).frontier_goal);
  request.budget.max_sim_time_s = 10.0;
  const NbvDecision late = DecideNextBestView(map, SessionConfig{}, SessionCounters{}, ontology, &late_state, request);
  EXPECT_FALSE(late.frontier_goal);
  EXPECT_EQ(late.target_id, 1u) << late.done_detail;
}

}  // namespace
}  // namespace save::planner
