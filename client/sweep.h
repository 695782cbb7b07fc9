// A benchmark matrix as data, with no gRPC in it: the episodes of worlds x strategies x
// parameter grid x repeats, the `save explore` arguments of each, the sweep file that
// holds them (DIR/sweep.tsv), and the job files that run one episode per task on a
// cluster: a Slurm job array and a Kubernetes Indexed Job (docs/deploy.md).
//
// A local `save benchmark` and a cluster sweep build the same matrix with BuildMatrix and
// run every episode with the same EpisodeArgs, so `save benchmark --collect DIR` of a
// sweep gives the tables and figures a local run of the matrix gives.
//
//   Matrix m;
//   if (!BuildMatrix(settings, &m, &error)) ...
//   WriteSweepFile(m, dir + "/sweep.tsv", &error);        // what the tasks read
//   std::string job = SlurmArrayScript(m, slurm_options);  // or KubernetesIndexedJob(...)
//   Matrix again;  ReadSweepFile(dir + "/sweep.tsv", &again, &error);
//   std::vector<std::string> args = EpisodeArgs(again, again.episodes[i], dir, threads);
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace save::client {

/* What every episode of the matrix shares, and what spans it. */
struct MatrixSettings {
  std::vector<std::string> worlds, strategies;
  int repeats = 1;
  // The grid: flag name (without --) and its values, e.g. {"camera-width", {"320", "640"}};
  // every combination is its own series of episodes.
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  // Flags every episode gets (name without --, value), already checked.
  std::vector<std::pair<std::string, std::string>> common;
  std::string worlds_dir;   // empty: the binaries' default
  // A Gazebo world's --model-path, --stand-in-boxes and --class-map for every episode
  // (absolute; empty: not given, the episodes' defaults; the class map may be "none").
  std::string model_path, stand_in_boxes, class_map;
  // The visibility oracles' cache the episodes read: relative to the benchmark directory
  // (a sweep's "oracle", filled once before its tasks start) or absolute.
  std::string oracle_cache = "oracle";
};

/* One episode. `params` is the grid point, "name=value,name=value" in the grid's order
   ("" without a grid); `flags` the grid point's flags. */
struct Episode {
  int index = 0;
  std::string world, strategy, params;
  int repeat = 1;
  std::vector<std::pair<std::string, std::string>> flags;

  /* The series this episode belongs to in tables and figures: the strategy, or
     "strategy@params" with a grid. */
  std::string Series() const { return params.empty() ? strategy : strategy + "@" + params; }
  /* Its directory, relative to the benchmark's: runs/WORLD/SERIES/rK. */
  std::string RelativeDir() const;
};

struct Matrix {
  MatrixSettings settings;
  std::vector<Episode> episodes;   // world-major, then strategy, grid point, repeat
  std::vector<std::string> series; // strategies x grid points, in that order
};

/* A number as a flag's value: the shortest text that reads back as `v` ("0.005", not
   "0.0050000000000000001"), so the episode gets exactly what the user gave. */
std::string FlagText(double v);

/* The flags a grid may span and an episode may be given, and the check of one value:
   false with `error` naming the flag and its range. */
bool CheckEpisodeFlag(const std::string& name, const std::string& value, std::string* error);

/* The non-empty items of a comma-separated list ("a,,b" -> a, b). */
std::vector<std::string> SplitList(const std::string& s);

/* Parses --grid "name=v1,v2;name=v3,v4": each name once, each a flag CheckEpisodeFlag
   knows, at least one value. */
bool ParseGrid(const std::string& text, std::vector<std::pair<std::string, std::vector<std::string>>>* grid,
               std::string* error);

/* The episodes of `settings`: false with `error` when a world or strategy is named twice,
   or the matrix is empty or larger than 100,000 episodes. */
bool BuildMatrix(const MatrixSettings& settings, Matrix* matrix, std::string* error);

/* The `save explore` arguments of `episode` (after the program's path): its world,
   strategy, seed (the repeat), directory under `base_dir`, flags, the oracle cache
   (settings.oracle_cache, relative to `base_dir` unless absolute) and the servers'
   compute threads. */
std::vector<std::string> EpisodeArgs(const Matrix& matrix, const Episode& episode, const std::string& base_dir,
                                     int compute_threads);

/* The sweep file: a comment line, the settings, then one line per episode, tab-separated
   (docs/deploy.md). Written to a temporary name and renamed. */
bool WriteSweepFile(const Matrix& matrix, const std::string& path, std::string* error);
/* Reads it back; false with `error` naming the file and line when it is not one. */
bool ReadSweepFile(const std::string& path, Matrix* matrix, std::string* error);

struct SlurmOptions {
  std::string save_binary;    // absolute path of `save` on the cluster's nodes
  std::string base_dir;       // absolute path of the benchmark directory on a shared filesystem
  int cpus_per_task = 1;
  int max_parallel = 0;       // at most this many tasks at once; 0 = as the scheduler likes
  std::string partition;      // empty: the cluster's default
  std::string time_limit;     // e.g. "00:30:00"; empty: the partition's
  int mem_mib = 0;            // per task; 0 = the cluster's default
};
/* Whether `options` can be written into #SBATCH lines for a matrix of `episodes`: a
   directory without whitespace, quotes, '#', '%' or '\', a plain partition and time,
   at most 1001 tasks (Slurm's default MaxArraySize). */
bool CheckSlurmOptions(const SlurmOptions& options, size_t episodes, std::string* error);
/* An sbatch script: one array task per episode, each `save benchmark --task DIR`. */
std::string SlurmArrayScript(const Matrix& matrix, const SlurmOptions& options);

struct KubernetesOptions {
  std::string name = "save-sweep";   // the Job's name
  std::string image = "save:latest"; // the client image (deploy/Containerfile, target client)
  std::string claim = "save-sweep";  // the PersistentVolumeClaim holding the benchmark directory
  std::string mount = "/sweep";      // where the pods see it
  int parallelism = 2;
  int cpus_per_task = 1;
  int mem_mib = 512;                 // an apartment_4 episode peaked at 276 MiB (its three processes)
};
/* An Indexed Job: one completion index per episode, each `save benchmark --task MOUNT`. */
std::string KubernetesIndexedJob(const Matrix& matrix, const KubernetesOptions& options);

}  // namespace save::client
