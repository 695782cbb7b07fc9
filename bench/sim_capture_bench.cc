// sim.capture_640x480: one 640x480 labelled capture in prof_office from the spawn pose,
// rendered through the simulator's Scene (a BVH over the world's primitives with exact
// ray-primitive tests) and through Bullet, the same rays cast one by one with
// btCollisionWorld::rayTest and a ClosestRayResultCallback, in the same process. Both on
// one thread (Bullet's collision world is not thread-safe); ours on the servers' threads
// beside.
// They agree when >= 99.99 % of pixels have the same instance id and depths within 1 mm,
// and ours gives the same image on 1 and on the servers' threads, and on either packet
// lanes (AVX2 where the CPU has it, timed beside the portable ones).
// The sim.capture_gazebo_* cases do the same in the original S-AvE's Gazebo worlds, with
// their meshes, when SAVE_GAZEBO_DIR holds them (skipped otherwise), and time the YAML
// replica's capture beside.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "bench/bench_registry.h"
#include "sim/sensors/depth_camera.h"
#include "sim/world/bullet_world.h"
#include "sim/world/world_loader.h"

namespace save::sim {
namespace {

using bench::BenchOptions;
using bench::BenchResult;

/* Fraction of pixels with the same id and depth (within 1 mm, or both invalid). */
double Agreement(const DepthImage& a, const DepthImage& b) {
  size_t same = 0;
  for (size_t i = 0; i < a.depth_m.size(); ++i) {
    const bool both_invalid = std::isnan(a.depth_m[i]) && std::isnan(b.depth_m[i]);
    const bool depth_ok = both_invalid || std::abs(a.depth_m[i] - b.depth_m[i]) <= 1e-3f;
    if (a.instance_ids[i] == b.instance_ids[i] && depth_ok) ++same;
  }
  return double(same) / double(a.depth_m.size());
}

BenchResult Capture(const WorldSpec& world, const BenchOptions& options) {
  const Scene scene(world);
  const BulletWorld bullet(world, world.robot);
  const DepthCamera camera(world.camera, 1), threaded(world.camera);
  const Pose2D pose = world.spawn;
  DepthImage ours, ours_threaded, theirs;
  BenchResult result;
  // Both sides render into buffers kept from their previous run, as the simulator does.
  result.ours_ms = bench::MedianMs(options, [&] { camera.Render(scene, pose, nullptr, &ours); });
  result.threads = static_cast<unsigned>(threaded.threads());
  if (threaded.threads() > 1) {
    result.ours_threaded_ms = bench::MedianMs(options, [&] { threaded.Render(scene, pose, nullptr, &ours_threaded); });
  } else {
    ours_threaded = ours;
  }
  // On the portable lanes too, where the wide ones are in use: the same image, bit for bit.
  const bool wide = CurrentPacketLanes() == PacketLanes::kWide;
  double portable_ms = 0.0;
  bool lanes_agree = true;
  if (wide) {
    DepthImage portable;
    SetPacketLanes(PacketLanes::kPortable);
    portable_ms = bench::MedianMs(options, [&] { camera.Render(scene, pose, nullptr, &portable); });
    SetPacketLanes(PacketLanes::kWide);
    // Bit for bit (== would take -0 for +0).
    lanes_agree = portable.xyz_W.size() == ours.xyz_W.size() && portable.instance_ids == ours.instance_ids &&
                  std::memcmp(portable.xyz_W.data(), ours.xyz_W.data(), ours.xyz_W.size() * sizeof(float)) == 0;
  }
  result.baseline_ms = bench::MedianMs(options, [&] { camera.Render(bullet, pose, nullptr, &theirs); }, 3);
  const double agreement = Agreement(ours, theirs);
  result.agree = agreement >= 0.9999 && Agreement(ours, ours_threaded) == 1.0 && lanes_agree;
  size_t labelled = 0;
  for (const uint32_t id : ours.instance_ids) labelled += id != 0;
  std::ostringstream detail;
  detail.precision(4);
  detail << std::fixed << 100.0 * agreement << " % of pixels agree (ours on 1 and " << threaded.threads()
         << " threads give the same image); " << scene.num_primitives() << " primitives; "
         << labelled << " object pixels; " << ours.no_return << " no-return; "
         << 640 * 480 / result.ours_ms / 1000.0 << " M rays/s on one thread; ";
  if (wide) {
    detail << "AVX2 lanes (on the portable ones " << portable_ms << " ms, " << portable_ms / result.ours_ms
           << "x, " << (lanes_agree ? "the same image" : "A DIFFERENT IMAGE") << ")";
  } else {
    detail << "portable lanes (no AVX2 here)";
  }
  result.detail = detail.str();
  return result;
}

BenchResult Run(const BenchOptions& options) {
  return Capture(LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml"), options);
}

/* The same capture in the original S-AvE's Gazebo world NAME (its meshes, as Gazebo renders
   them) from SAVE_GAZEBO_DIR/worlds, against the YAML replica's capture, same pose. */
BenchResult RunGazebo(const std::string& name, const BenchOptions& options) {
  const char* gazebo = std::getenv("SAVE_GAZEBO_DIR");
  const std::string path = gazebo == nullptr ? "" : std::string(gazebo) + "/worlds/" + name + ".world";
  std::error_code ec;
  if (path.empty() || !std::filesystem::is_regular_file(path, ec)) {
    BenchResult skipped;
    skipped.skipped = "SAVE_GAZEBO_DIR has no worlds/" + name + ".world (the original S-AvE's Gazebo worlds)";
    return skipped;
  }
  BenchResult result = Capture(LoadWorldFile(path), options);
  const WorldSpec replica = LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/" + name + ".yaml");
  const DepthCamera camera(replica.camera, 1);
  const Scene scene(replica);
  DepthImage image;
  const double replica_ms = bench::MedianMs(options, [&] { camera.Render(scene, replica.spawn, nullptr, &image); });
  std::ostringstream detail;
  detail.precision(3);
  detail << std::fixed << "; the YAML replica's capture " << replica_ms << " ms (" << scene.num_primitives()
         << " primitives): the Gazebo world takes " << result.ours_ms / replica_ms << "x";
  result.detail += detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("sim.capture_640x480", "a 640x480 labelled capture in prof_office: Scene BVH vs Bullet rayTest per ray", Run);
SAVE_BENCHMARK("sim.capture_gazebo_prof_office", "the capture in the original's prof_office.world (meshes) vs Bullet, and vs the replica",
               [](const BenchOptions& o) { return RunGazebo("prof_office", o); });
SAVE_BENCHMARK("sim.capture_gazebo_rococolab", "the capture in the original's rococolab.world (meshes) vs Bullet, and vs the replica",
               [](const BenchOptions& o) { return RunGazebo("rococolab", o); });

}  // namespace save::sim
