#include "client/episode_setup.h"

#include <filesystem>
#include <iostream>

#include "client/channel.h"
#include "client/oracle.h"
#include "client/strategies.h"

namespace save::client {

bool EpisodeServers::Connect(const std::string& planner_address, const std::string& sim_address,
                             const std::string& worlds_dir, const std::string& log_dir, std::string* error,
                             int compute_threads, const ClientSecurity& security, const std::vector<std::string>& extra_sim_args) {
  std::string planner_at = planner_address, sim_at = sim_address;
  if (planner_at.empty()) {
    std::vector<std::string> planner_args, sim_args;
    if (compute_threads > 0) planner_args = {"--compute-threads", std::to_string(compute_threads)};
    sim_args = planner_args;
    if (!worlds_dir.empty()) sim_args.insert(sim_args.end(), {"--worlds", worlds_dir});
    sim_args.insert(sim_args.end(), extra_sim_args.begin(), extra_sim_args.end());
    planner_process_ = std::make_unique<ServerProcess>(ExecutableDir() + "/save-planner", planner_args,
                                                       log_dir + "/planner.log");
    sim_process_ = std::make_unique<ServerProcess>(ExecutableDir() + "/save-sim", sim_args, log_dir + "/sim.log");
    if (!planner_process_->Start(std::chrono::seconds(30), error) || !sim_process_->Start(std::chrono::seconds(30), error)) {
      *error = "cannot start the servers: " + *error + " (logs: " + log_dir + "/planner.log, " + log_dir + "/sim.log)";
      return false;
    }
    planner_at = planner_process_->address();
    sim_at = sim_process_->address();
  }
  const ClientSecurity none;
  const ClientSecurity& used = embedded() ? none : security;
  planner_ = v1::Planner::NewStub(MakeChannel(planner_at, used));
  sim_ = v1::Simulator::NewStub(MakeChannel(sim_at, used));
  return true;
}

void AttachOracle(const std::string& worlds_dir, const sim::WorldLoadOptions& world_options, const std::string& cache_dir,
                  bool live, const std::string& command, EpisodeOptions* options) {
  OracleRequest request;
  request.world = options->world;
  request.worlds_dir = worlds_dir;
  request.world_options = world_options;
  request.cache_dir = cache_dir;
  request.resolution_m = options->resolution_m;
  request.with_surfaces = true;   // the episode's precision
  OracleAnswer answer;
  std::string error;
  const auto progress = [&](uint64_t done, uint64_t total) {
    if (live) std::cerr << "\rvisibility oracle (once per world): pose " << done << " / " << total << std::flush;
  };
  if (!LoadOrComputeOracle(request, progress, &answer, &error)) {
    // Not fatal: the episode still runs, with ori_achievable unknown.
    std::cerr << command << ": no visibility oracle (" << error << "); ori_achievable will be null\n";
    return;
  }
  if (live && !answer.from_cache) std::cerr << "\n";
  if (!answer.cache_warning.empty()) std::cerr << command << ": " << answer.cache_warning << "\n";
  options->visible.clear();
  options->surfaces = std::move(answer.surfaces);
  for (const sim::ObjectVisibility& o : answer.result.objects) {
    VisibleVoxels v{o.instance_id, o.truth_voxels, o.visible};
    options->visible.push_back(std::move(v));
  }
}

std::string ResolveWorldFile(bool worlds_given, const std::string& sim_address, std::string* world, std::string* worlds_dir) {
  std::string dir, name;
  if (!sim::SplitWorldPath(*world, &dir, &name)) return "";
  if (worlds_given) return "--world is a file's path, whose directory is the world directory: drop --worlds";
  if (!sim_address.empty()) {
    return "--world as a file's path needs the simulator this command starts: drop --sim, or give a name the running one knows";
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(*world, ec)) return "--world: no such file " + *world;
  *worlds_dir = dir;
  *world = name;
  return "";
}

bool PrepareEpisode(const EpisodeSetup& setup, bool live, EpisodeOptions* options, EpisodeServers* servers,
                    std::string* error, bool* usage_error) {
  std::error_code ec;
  std::filesystem::create_directories(setup.out, ec);
  if (ec) {
    *error = "cannot create " + setup.out + ": " + ec.message();
    return false;
  }
  CatchStopSignals();
  sim::WorldLoadOptions world_options;
  if (!setup.world_flags.Parse(&world_options, error)) {
    if (usage_error != nullptr) *usage_error = true;
    return false;
  }
  if (!servers->Connect(setup.planner_address, setup.sim_address, setup.worlds_dir, setup.out, error,
                        setup.compute_threads, setup.security, setup.world_flags.Args())) {
    return false;
  }
  if (setup.check_strategy) {
    // The strategy is the planner's to know: one built with strategies of its own takes
    // their names too.
    PlannerListing listing;
    bool unimplemented = false;
    if (FetchListing(servers->planner(), &listing, error, &unimplemented)) {
      if (std::string unknown = UnknownStrategy(listing, "--strategy", options->strategy); !unknown.empty()) {
        *error = std::move(unknown);
        if (usage_error != nullptr) *usage_error = true;
        return false;
      }
    } else if (unimplemented) {
      // A planner older than ListStrategies: it still refuses an unknown name itself, at the
      // first decision.
      std::cerr << setup.command << ": the planner cannot list its strategies; --strategy is checked at the first decision\n";
      error->clear();
    } else {
      return false;
    }
  }
  if (!setup.no_oracle) AttachOracle(setup.worlds_dir, world_options, setup.oracle_cache, live, setup.command, options);
  return true;
}

}  // namespace save::client
