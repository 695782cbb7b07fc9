// What `save explore` and `save teleop` set up before an episode: the two servers (given
// addresses, or save-planner and save-sim started as children) and the visibility oracle.
//
//   EpisodeServers servers;
//   if (!servers.Connect(planner_address, sim_address, worlds_dir, out, &error)) ...
//   AttachOracle(worlds_dir, cache, live, &options);
//   RunEpisode(servers.planner(), servers.sim(), options, ...);
#pragma once

#include <memory>
#include <string>

#include "client/channel.h"
#include "client/episode.h"
#include "client/server_process.h"
#include "sim/world/world_flags.h"

namespace save::client {

class EpisodeServers {
 public:
  /* With both addresses empty, starts save-planner and save-sim (from this executable's
     directory; the simulator with `worlds_dir` when given) on free loopback ports, their
     logs in log_dir/{planner,sim}.log. False with `error` when they do not come up. */
  /* compute_threads > 0 is passed to servers it starts (--compute-threads). */
  /* `security`: TLS and token for servers given by address (the ones it starts need none). */
  /* `sim_args`: more flags for the simulator it starts (--model-path, --stand-in-boxes). */
  bool Connect(const std::string& planner_address, const std::string& sim_address, const std::string& worlds_dir,
               const std::string& log_dir, std::string* error, int compute_threads = 0,
               const ClientSecurity& security = {}, const std::vector<std::string>& sim_args = {});
  bool embedded() const { return planner_process_ != nullptr; }
  v1::Planner::Stub& planner() { return *planner_; }
  v1::Simulator::Stub& sim() { return *sim_; }

 private:
  std::unique_ptr<ServerProcess> planner_process_, sim_process_;
  std::unique_ptr<v1::Planner::Stub> planner_;
  std::unique_ptr<v1::Simulator::Stub> sim_;
};

/* Loads (or computes and caches) the oracle of options->world into options->visible.
   On failure the episode runs without it: a warning on stderr, ori_achievable null. */
void AttachOracle(const std::string& worlds_dir, const sim::WorldLoadOptions& world_options, const std::string& cache_dir,
                  bool live, const std::string& command, EpisodeOptions* options);

/* What `save explore` and `save teleop` do before their loop: create `out`, catch
   SIGINT/SIGTERM (they end the episode in order), connect or start the servers (logs in
   `out`), with `check_strategy` check options->strategy against the planner's list (a
   planner older than ListStrategies checks it at the first decision), then attach the
   oracle unless `no_oracle`. False with `error` when `out` cannot be created or the
   servers do not come up, and with `usage_error` set too when the planner does not know
   the strategy (before the oracle costs anything). */
struct EpisodeSetup {
  std::string command;                     // "save explore", for messages
  std::string planner_address, sim_address;  // both empty: start them
  std::string worlds_dir, oracle_cache, out;
  bool no_oracle = false;
  int compute_threads = 0;                 // for the servers it starts; 0 = their default
  ClientSecurity security;                 // for servers given by address
  bool check_strategy = true;              // options->strategy must be one the planner knows
  sim::WorldOptionFlags world_flags;       // a Gazebo world's --model-path, --stand-in-boxes: for the
                                           // simulator it starts and the oracle
};
/* `--world` given as a world file's path (sim::SplitWorldPath): sets `worlds_dir` to its
   directory and `world` to its name. The error to report when that cannot be (a --worlds
   given too, or a simulator given by address), else "". */
std::string ResolveWorldFile(bool worlds_given, const std::string& sim_address, std::string* world, std::string* worlds_dir);

bool PrepareEpisode(const EpisodeSetup& setup, bool live, EpisodeOptions* options, EpisodeServers* servers,
                    std::string* error, bool* usage_error = nullptr);

}  // namespace save::client
