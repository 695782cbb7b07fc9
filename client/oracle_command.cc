#include <unistd.h>

#include <iomanip>
#include <iostream>

#include "client/commands.h"
#include "client/episode_setup.h"
#include "client/oracle.h"
#include "common/flags.h"

namespace save::client {

int RunOracle(int argc, const char* const* argv) {
  OracleRequest request;
  bool recompute = false;
  int64_t yaw_steps = request.options.yaw_steps, image_width = request.options.image_width_px;
  FlagParser flags("save oracle",
                   "Computes which ground-truth voxels of each object the robot's camera can see from\n"
                   "at least one reachable pose (the bound behind ori_achievable, docs/metrics.md):\n"
                   "poses on a lattice over the floor reachable from the spawn, every yaw step,\n"
                   "rendered noise-free. The result is cached per world, resolution and fingerprint\n"
                   "(which includes the sampling options); save explore, save teleop and save benchmark\n"
                   "read the entry of the default options at 0.05 m, so other options only make\n"
                   "separate entries for study.");
  flags.AddString("world", &request.world, "NAME|FILE", "world to analyse (required): a name, or a world file's path");
  flags.AddString("worlds", &request.worlds_dir, "DIR", "world directory (default: " + DefaultWorldsDir() + ")");
  flags.AddString("cache", &request.cache_dir, "DIR", "cache directory (default: " + DefaultOracleCacheDir() + ")");
  flags.AddDouble("resolution", &request.resolution_m, "M", "voxel size, as the planner session's (default 0.05)");
  flags.AddDouble("pose-step", &request.options.pose_step_m, "M", "spacing of the sampled camera positions (default 0.2)");
  flags.AddInt("yaw-steps", &yaw_steps, "N", "yaws per position (default 12)");
  flags.AddInt("image-width", &image_width, "PX", "render width, field of view unchanged (default 320)");
  flags.AddBool("recompute", &recompute, "ignore the cache and compute again");
  sim::WorldOptionFlags world_flags;
  world_flags.Add(&flags);
  flags.SetEpilog("Example: save oracle --world prof_office\n"
                  "Exit codes: 0 success, 1 when the world does not load or the cache cannot be written,\n"
                  "2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (request.world.empty()) return flags.UsageError("--world is required");
  if (const std::string e = ResolveWorldFile(flags.WasSet("worlds"), "", &request.world, &request.worlds_dir); !e.empty()) {
    return flags.UsageError(e);
  }
  if (std::string e; !world_flags.Parse(&request.world_options, &e)) return flags.UsageError(e);
  if (!(request.resolution_m >= 0.01 && request.resolution_m <= 1.0)) return flags.UsageError("--resolution must be in [0.01, 1]");
  if (!(request.options.pose_step_m >= 0.05 && request.options.pose_step_m <= 2.0)) return flags.UsageError("--pose-step must be in [0.05, 2]");
  if (yaw_steps < 1 || yaw_steps > 360) return flags.UsageError("--yaw-steps must be in [1, 360]");
  if (image_width < 8 || image_width > 4096) return flags.UsageError("--image-width must be in [8, 4096]");
  request.options.yaw_steps = static_cast<int>(yaw_steps);
  request.options.image_width_px = static_cast<int>(image_width);
  request.recompute = recompute;
  const bool live = isatty(STDERR_FILENO);
  const auto progress = [&](uint64_t done, uint64_t total) {
    if (live) std::cerr << "\rrendering poses " << done << " / " << total << std::flush;
  };
  OracleAnswer answer;
  std::string error;
  const bool ok = LoadOrComputeOracle(request, progress, &answer, &error);
  if (live && ok && !answer.from_cache) std::cerr << "\n";
  if (!ok) {
    std::cerr << "save oracle: " << error << "\n";
    return 1;
  }
  if (!answer.cache_warning.empty()) std::cerr << "save oracle: " << answer.cache_warning << "\n";
  const sim::VisibilityResult& r = answer.result;
  std::cout << "world " << r.world << " at " << r.resolution_m << " m: " << r.reachable_cells << " reachable floor cells, "
            << r.poses << " camera poses";
  if (answer.from_cache) {
    std::cout << " (cached)\n";
  } else {
    std::cout << std::fixed << std::setprecision(1) << " in " << answer.seconds << " s\n";
  }
  std::cout << "\n  id  object                                  truth  visible  visible%\n";
  uint64_t truth = 0, visible = 0;
  for (const sim::ObjectVisibility& o : r.objects) {
    std::string label = answer.labels.count(o.instance_id) ? answer.labels.at(o.instance_id) : "?";
    if (label.size() > 38) label = label.substr(0, 38);
    truth += o.truth_voxels;
    visible += o.visible.size();
    std::cout << std::setw(4) << o.instance_id << "  " << std::left << std::setw(38) << label << std::right << std::setw(7)
              << o.truth_voxels << std::setw(9) << o.visible.size() << std::fixed << std::setprecision(1) << std::setw(9)
              << (o.truth_voxels ? 100.0 * o.visible.size() / o.truth_voxels : 0.0) << "\n";
  }
  std::cout << "      all" << std::string(36, ' ') << std::setw(7) << truth << std::setw(9) << visible << std::setw(9)
            << (truth ? 100.0 * visible / truth : 0.0) << "\n\ncache: " << answer.cache_path << "\n";
  return 0;
}

}  // namespace save::client
