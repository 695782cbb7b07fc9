#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "client/benchmark.h"
#include "client/commands.h"
#include "client/episode.h"
#include "client/episode_setup.h"
#include "client/map_profiles.h"
#include "client/oracle.h"
#include "client/sweep.h"
#include "common/flags.h"

namespace save::client {
namespace {

std::string Rounded(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

}  // namespace

int RunExplore(int argc, const char* const* argv) {
  EpisodeOptions options;
  std::string out, planner_address, sim_address, worlds_dir, oracle_cache;
  bool no_oracle = false, plot = false;
  double budget_sim_s = 0.0;
  int64_t seed = 0, max_steps = options.max_steps;
  FlagParser flags("save explore",
                   "Runs one exploration episode: capture, IntegrateScan, NextBestView, ExecutePath,\n"
                   "ReportOutcome until the planner answers DONE. Without --planner/--sim it starts\n"
                   "save-planner and save-sim itself on free loopback ports and stops them at the end.\n"
                   "Writes DIR/timeline.csv, DIR/summary.json, DIR/objects.csv, DIR/decisions.csv,\n"
                   "DIR/map.ot and the layers of map.png in DIR/map/ (docs/metrics.md, docs/benchmark.md);\n"
                   "--plot draws DIR/map.png with the ORI figure. ori_achievable comes from the visibility oracle of the world\n"
                   "(save oracle), computed on first use and cached.");
  flags.AddString("world", &options.world, "NAME|FILE",
                  "world to explore (required): a name in the world directory (see worlds/), or a world file's path, "
                  "YAML or Gazebo .world/.sdf, whose directory becomes the world directory");
  flags.AddString("strategy", &options.strategy, "NAME", "a strategy the planner knows (save strategies lists them; default s-ave)");
  flags.AddString("out", &out, "DIR", "where the episode's files go (required)");
  flags.AddString("planner", &planner_address, "HOST:PORT", "a running planner (default: start one)");
  flags.AddString("sim", &sim_address, "HOST:PORT", "a running simulator (default: start one)");
  flags.AddString("worlds", &worlds_dir, "DIR",
                  "world directory: of the simulator this command starts, and where the oracle reads the world "
                  "(default: " + DefaultWorldsDir() + ")");
  flags.AddString("oracle-cache", &oracle_cache, "DIR", "visibility oracle cache (default: " + DefaultOracleCacheDir() + ")");
  flags.AddBool("no-oracle", &no_oracle, "skip the visibility oracle: ori_achievable is written as null");
  flags.AddBool("plot", &plot, "draw DIR/ori_WORLD.png, ORI over sim time, and DIR/map.png, the final map from above, with gnuplot");
  flags.AddString("session", &options.session_id, "ID", "planner session to use; replaced if it exists (default explore)");
  flags.AddDouble("budget-sim-s", &budget_sim_s, "S", "stop after this much simulated time (default: no limit)");
  flags.AddInt("seed", &seed, "N", "seed of the simulated depth noise (default: the simulator's)");
  flags.AddInt("max-steps", &max_steps, "N", "stop after this many decisions (default 200)");
  int64_t camera_width = 0;
  flags.AddInt("camera-width", &camera_width, "PX", "render the camera this wide, 4:3, field of view kept (default: the world's, 640)");
  flags.AddDouble("depth-noise-m", &options.depth_noise_m, "M",
                  "depth noise standard deviation, so that seeds give different runs (default 0: the world's, none)");
  flags.AddDouble("capture-rate-hz", &options.capture_rate_hz, "HZ", "captures per sim second while driving (default 1)");
  int64_t views_per_object = 0;
  flags.AddInt("views-per-object", &views_per_object, "N",
               "views the robot reaches of an object before the planner moves on, [1, 100] (default 1, as the paper)");
  std::string map_profile = DefaultMapProfile(), shadow_maps;
  flags.AddString("map-profile", &map_profile, "NAME",
                  "the planner map's occupancy model: " + MapProfileNames() + " (default " + DefaultMapProfile() +
                      "; octomap is the paper's; docs/metrics.md)");
  flags.AddString("shadow-maps", &shadow_maps, "LIST",
                  "also map the same captures with these profiles, each in a session of its own that plans nothing; "
                  "summary.json's shadow_maps scores each (ORI, ORI achievable, precision)");
  int64_t compute_threads = 0;
  flags.AddInt("compute-threads", &compute_threads, "N",
               "threads each server it starts computes one call on, [0, 64] (default 0: the cores, at most 2; "
               "save benchmark gives its episodes their share)");
  sim::WorldOptionFlags world_flags;
  world_flags.Add(&flags);
  ClientSecurity security;
  AddSecurityFlags(&flags, &security);
  flags.AddDouble("reconnect-s", &options.planner_retry.reconnect_s, "S",
                  "with --planner: how long to keep retrying a planner that went away (restarting), [0, 3600] "
                  "(default 30; every change carries its idempotency key, so nothing applies twice)");
  options.planner_retry.reconnect_s = 30.0;
  flags.SetEpilog(
      "Example: save explore --world prof_office --strategy s-ave --out runs/office\n"
      "         save explore --world ~/gazebo/office.world --model-path ~/gazebo/models --out runs/gz\n"
      "Ctrl-C (or SIGTERM) ends the episode early: the files are written with end_reason\n"
      "INTERRUPTED and the servers it started are stopped. When a server fails mid-episode the\n"
      "files hold the steps so far, end_reason ERROR.\n"
      "Exit codes: 0 when the episode ran to its end (or was interrupted), 1 when a server or --plot\n"
      "failed, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (options.world.empty()) return flags.UsageError("--world is required");
  if (out.empty()) return flags.UsageError("--out is required");
  if (const std::string e = ResolveWorldFile(flags.WasSet("worlds"), sim_address, &options.world, &worlds_dir); !e.empty()) {
    return flags.UsageError(e);
  }
  // The flags a benchmark passes to its episodes are checked against the table its grid
  // is checked against (client/sweep.h), so the two can never disagree on a range.
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"budget-sim-s", FlagText(budget_sim_s)},
           {"max-steps", std::to_string(max_steps)},
           {"depth-noise-m", FlagText(options.depth_noise_m)},
           {"camera-width", std::to_string(camera_width)},
           {"views-per-object", std::to_string(views_per_object)},
           {"map-profile", map_profile}}) {
    std::string error;
    if (flags.WasSet(name) && !CheckEpisodeFlag(name, value, &error)) return flags.UsageError(error);
  }
  options.camera_width_px = static_cast<uint32_t>(camera_width);
  if (const MapProfile* profile = FindMapProfile(map_profile); profile != nullptr) options.sensor_model = profile->sensor_model;
  for (const std::string& name : SplitList(shadow_maps)) {
    const MapProfile* profile = FindMapProfile(name);
    if (profile == nullptr) return flags.UsageError("--shadow-maps: no map profile '" + name + "' (" + MapProfileNames() + ")");
    options.shadow_maps.emplace_back(name, profile->sensor_model);
  }
  if (seed < 0) return flags.UsageError("--seed must be >= 0");
  if (planner_address.empty() != sim_address.empty()) return flags.UsageError("give both --planner and --sim, or neither");
  if (!(options.capture_rate_hz >= 0.1 && options.capture_rate_hz <= 30.0)) return flags.UsageError("--capture-rate-hz must be in [0.1, 30]");
  options.views_per_object = static_cast<uint32_t>(views_per_object);
  if (compute_threads < 0 || compute_threads > 64) return flags.UsageError("--compute-threads must be in [0, 64]");
  if (compute_threads > 0 && !planner_address.empty()) {
    return flags.UsageError("--compute-threads sets the servers explore starts; give it to running servers themselves");
  }
  if (options.session_id.empty()) return flags.UsageError("--session must not be empty");
  if (!(options.planner_retry.reconnect_s >= 0 && options.planner_retry.reconnect_s <= 3600)) {
    return flags.UsageError("--reconnect-s must be in [0, 3600]");
  }
  if (planner_address.empty()) options.planner_retry.reconnect_s = 0;   // its own planner does not come back
  std::string security_error;
  if (!security.Load(&security_error)) return flags.UsageError(security_error);
  for (const std::string& address : {planner_address, sim_address}) {
    if (!address.empty() && !security.SafeFor(address, &security_error)) return flags.UsageError(security_error);
  }
  options.budget_sim_s = budget_sim_s;
  options.seed = static_cast<uint64_t>(seed);
  options.max_steps = static_cast<int>(max_steps);

  // Ctrl-C or SIGTERM from here on ends the episode with its files (INTERRUPTED).
  const bool live = isatty(STDERR_FILENO);
  EpisodeServers servers;
  std::string connect_error;
  bool usage_error = false;
  const EpisodeSetup setup{"save explore", planner_address, sim_address, worlds_dir, oracle_cache, out, no_oracle,
                           static_cast<int>(compute_threads), security, /*check_strategy=*/true, world_flags};
  if (!PrepareEpisode(setup, live, &options, &servers, &connect_error, &usage_error)) {
    if (usage_error) return flags.UsageError(connect_error);
    std::cerr << "save explore: " << connect_error << "\n";
    return 1;
  }
  const auto progress = [&](const TimelineRow& r) {
    if (!live) return;
    std::cerr << "\r\033[K" << std::fixed << std::setprecision(1) << "sim " << r.sim_time_s << " s  objects seen "
              << r.objects_detected << ", processed " << r.objects_processed << "  views " << r.views_reached << "  ORI "
              << std::setprecision(3) << r.ori;
    if (r.ori_achievable >= 0) std::cerr << " (of achievable " << r.ori_achievable << ")";
    std::cerr << "  ONI " << r.oni << std::flush;
  };
  options.stop_requested = StopRequested;
  EpisodeResult result;
  std::string error;
  const bool ok = RunEpisode(servers.planner(), servers.sim(), options, progress, &result, &error);
  if (live) std::cerr << "\n";
  std::string write_error;
  const bool written = !result.timeline.empty() && WriteEpisodeFiles(result, out, &write_error);
  if (!ok) {
    std::cerr << "save explore: " << error << "\n";
    if (servers.embedded()) std::cerr << "server logs: " << out << "/planner.log, " << out << "/sim.log\n";
    if (written) std::cerr << "the steps so far are in " << out << "\n";
    return 1;
  }
  if (!written) {
    std::cerr << "save explore: " << write_error << "\n";
    return 1;
  }
  const TimelineRow& last = result.timeline.back();
  std::cout << std::fixed << std::setprecision(3) << "world " << result.world << ", strategy " << result.strategy << ": ORI "
            << last.ori << ", ONI " << last.oni << " (" << last.objects_detected << " of " << result.objects_total
            << " objects), ORI achievable "
            << (last.ori_achievable >= 0 ? Rounded(last.ori_achievable) : std::string("unknown")) << ", "
            << last.views_reached << " views, " << std::setprecision(1) << last.path_length_m << " m, sim "
            << last.sim_time_s << " s, wall " << last.wall_time_s << " s; ended " << result.end_reason << ": "
            << result.end_detail << "\nfiles: " << out << "/{timeline.csv,summary.json,objects.csv,decisions.csv,map.ot,map/}\n";
  if (!result.oracle_note.empty()) std::cerr << "save explore: " << result.oracle_note << "\n";
  if (plot) {
    RunRecord run;
    run.world = result.world;
    run.strategy = result.strategy;
    run.dir = std::filesystem::absolute(out).lexically_normal().string();
    LoadRun(&run);
    std::vector<std::string> pngs;
    std::string plot_error;
    if (!DrawFigures({run}, {run.world}, {run.strategy}, run.dir, false, &pngs, &plot_error)) {
      std::cerr << "save explore: " << plot_error << "\n";
      return 1;
    }
    for (const std::string& png : pngs) std::cout << "plot: " << png << "\n";
  }
  return 0;
}

}  // namespace save::client
