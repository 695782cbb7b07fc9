#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "client/benchmark.h"
#include "sim/world/world_flags.h"
#include "client/commands.h"
#include "client/map_profiles.h"
#include "client/oracle.h"
#include "client/server_process.h"
#include "client/strategies.h"
#include "client/sweep.h"
#include "common/flags.h"

namespace save::client {
namespace {

const std::vector<std::string> kPaperWorlds = {"prof_office", "phd_office", "apartment_4", "rococolab", "test_apartment_2"};

std::string Clock(double seconds) {
  const int s = static_cast<int>(seconds);
  std::ostringstream out;
  out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

struct Job {
  const Episode* episode = nullptr;
  RunRecord run;
  pid_t pid = -1;
  int exit_code = -1;
  bool done = false;
};

// The record of `episode` of a matrix whose directory is `base`: what its tables call it
// and where its files are. Its summary is not read yet.
RunRecord RecordOf(const Episode& episode, const std::string& base) {
  RunRecord run;
  run.world = episode.world;
  run.strategy = episode.Series();
  run.repeat = episode.repeat;
  run.dir = base + "/" + episode.RelativeDir();
  return run;
}

// Reads the episode's summary and decides whether it counts: it must have run to its
// end (exit code 0 when known, -1 when not, as for a cluster task's) and not ended in
// ERROR or INTERRUPTED. Only episodes that count go into the tables and figures.
void Judge(RunRecord* run, int exit_code) {
  LoadRun(run);
  const std::string end = run->ok ? run->summary["end_reason"] : "";
  if (exit_code > 0 || !run->ok || end == "ERROR" || end == "INTERRUPTED") {
    if (run->ok) run->error = (exit_code > 0 ? "save explore exited with " + std::to_string(exit_code) + ", " : "") +
                              "end_reason " + end;
    if (run->error.empty()) run->error = "save explore exited with " + std::to_string(exit_code);
    run->ok = false;
  }
}

std::string Outcome(const RunRecord& run) {
  std::ostringstream line;
  line << run.world << " " << StrategyLabel(run.strategy) << " r" << run.repeat << ": ";
  if (run.ok) {
    const double sim = run.Number("sim_time_s"), wall = run.Number("wall_time_s");
    line << std::fixed << std::setprecision(3) << "ORI " << run.Number("ori") << ", ONI " << run.Number("oni")
         << std::setprecision(0) << ", sim " << sim << " s in " << std::setprecision(1) << wall << " s ("
         << (wall > 0 ? sim / wall : 0.0) << "x), " << run.summary.at("end_reason");
  } else {
    line << "FAILED (" << run.error << "; log " << run.dir << "/explore.log)";
  }
  return line.str();
}

// results.csv, summary.md and the figures of `runs` (and the Human runs under
// `human_dir`), then the side-by-side table on stdout. The same for a local run and a
// collected sweep. False when a file or a figure could not be written.
bool Report(std::vector<RunRecord> runs, const Matrix& matrix, const std::string& human_dir, const std::string& base,
            bool no_plots) {
  std::vector<std::string> shown = matrix.series;
  if (!human_dir.empty()) {
    std::string error;
    std::vector<RunRecord> human = FindHumanRuns(human_dir, &error);
    if (!error.empty()) std::cerr << "save benchmark: --human: " << error << "\n";
    std::cerr << "human runs from " << human_dir << ": " << human.size() << "\n";
    if (!human.empty()) shown.push_back("human");
    runs.insert(runs.end(), human.begin(), human.end());
  }
  const std::vector<std::string>& worlds = matrix.settings.worlds;
  // The figures first: the summary links the episodes' map.png that were drawn.
  bool plots_ok = true;
  std::vector<std::string> figures;
  std::string plot_error;
  if (!no_plots && !DrawFigures(runs, worlds, shown, base, true, &figures, &plot_error)) plots_ok = false;
  std::string error;
  if (!WriteResultsCsv(runs, base + "/results.csv", &error) ||
      !WriteSummaryMarkdown(runs, worlds, shown, base + "/summary.md", &error)) {
    std::cerr << "save benchmark: " << error << "\n";
    return false;
  }
  if (!plots_ok) std::cerr << "save benchmark: " << plot_error << "\n";
  std::cout << "results: " << base << "/results.csv\nsummary: " << base << "/summary.md\n";
  if (!figures.empty()) std::cout << "figures:";
  for (const std::string& f : figures) std::cout << "\n  " << f;
  if (!figures.empty()) std::cout << "\n";
  std::ifstream summary(base + "/summary.md");
  std::string line;
  bool in_final = false;
  while (std::getline(summary, line)) {   // the side-by-side table, for the terminal
    if (line == "## Final ORI") in_final = true;
    if (in_final && line.rfind("Episodes left out", 0) == 0) break;
    if (in_final) std::cout << line << "\n";
  }
  return plots_ok;
}

// The CPUs this process may run on: Slurm's allocation when it says, else the affinity
// mask (a container's cpuset), else the machine's.
unsigned AvailableCpus() {
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK"); slurm != nullptr && std::atoi(slurm) > 0) {
    return static_cast<unsigned>(std::atoi(slurm));
  }
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return static_cast<unsigned>(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// `save benchmark --task DIR`: runs one episode of the sweep in DIR, the one --index (or
// the scheduler's SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX) names, by becoming its
// `save explore`: the scheduler's signals (a preemption's SIGTERM) reach it directly.
/* Asks the save-planner beside save which strategies it knows, checks `strategies`
   against them and takes its labels for the report. False with the usage error in
   `error`, or with `error` empty when the planner could not be asked (said on stderr). */
bool CheckStrategies(const std::vector<std::string>& strategies, std::string* error) {
  PlannerListing listing;
  std::string why;
  if (!LocalPlannerListing(std::filesystem::temp_directory_path().string(), &listing, &why)) {
    std::cerr << "save benchmark: " << why << "\n";
    error->clear();
    return false;
  }
  for (const std::string& strategy : strategies) {
    if (std::string unknown = UnknownStrategy(listing, "--strategies", strategy); !unknown.empty()) {
      *error = std::move(unknown);
      return false;
    }
  }
  UseStrategyLabels(listing);
  return true;
}

int RunTask(const std::string& dir, int64_t index, bool index_set) {
  Matrix matrix;
  std::string error;
  if (!ReadSweepFile(dir + "/sweep.tsv", &matrix, &error)) {
    std::cerr << "save benchmark --task: " << error << "\n";
    return 2;
  }
  if (!index_set) {
    for (const char* name : {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"}) {
      const char* value = std::getenv(name);
      if (value == nullptr || *value == '\0') continue;
      char* end = nullptr;
      index = std::strtoll(value, &end, 10);
      if (*end != '\0') {
        std::cerr << "save benchmark --task: $" << name << " is not an index: '" << value << "'\n";
        return 2;
      }
      index_set = true;
      break;
    }
  }
  if (!index_set) {
    std::cerr << "save benchmark --task: no --index, and neither $SLURM_ARRAY_TASK_ID nor $JOB_COMPLETION_INDEX is set\n";
    return 2;
  }
  if (index < 0 || index >= static_cast<int64_t>(matrix.episodes.size())) {
    std::cerr << "save benchmark --task: index " << index << " is not in [0, " << matrix.episodes.size() << ")\n";
    return 2;
  }
  const Episode& episode = matrix.episodes[static_cast<size_t>(index)];
  const std::string base = std::filesystem::absolute(dir).lexically_normal().string();
  const std::string run_dir = base + "/" + episode.RelativeDir();
  // A rerun starts afresh: files of a failed or preempted attempt must not pass for its.
  std::error_code ec;
  std::filesystem::remove_all(run_dir, ec);
  if (!ec) std::filesystem::create_directories(run_dir, ec);
  if (ec) {
    std::cerr << "save benchmark --task: cannot empty and create " << run_dir << ": " << ec.message() << "\n";
    return 1;
  }
  std::vector<std::string> args = EpisodeArgs(matrix, episode, base, EpisodeComputeThreads(AvailableCpus(), 1));
  args.insert(args.begin(), ExecutableDir() + "/save");
  std::cout << "episode " << index << " of " << matrix.episodes.size() << ": " << episode.world << " "
            << StrategyLabel(episode.Series()) << " r" << episode.repeat << " -> " << run_dir << " (log explore.log)"
            << std::endl;
  const std::string log = run_dir + "/explore.log";
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::cerr << "save benchmark --task: cannot write " << log << "\n";
    return 1;
  }
  const int saved_stderr = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);   // not inherited by the episode
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  const std::string message = "save benchmark --task: cannot run " + args[0] + ": " + std::strerror(errno) + "\n";
  if (saved_stderr >= 0 && ::write(saved_stderr, message.data(), message.size()) < 0) return 1;
  return 1;
}

// `save benchmark --collect DIR`: the tables and figures of a sweep's episodes, and what
// is missing or failed, with the command that reruns each.
int Collect(const std::string& dir, const std::string& human_dir, bool no_plots) {
  Matrix matrix;
  std::string error;
  if (!ReadSweepFile(dir + "/sweep.tsv", &matrix, &error)) {
    std::cerr << "save benchmark --collect: " << error << "\n";
    return 2;
  }
  if (!CheckStrategies(matrix.settings.strategies, &error)) {
    std::cerr << "save benchmark --collect: " << (error.empty() ? "the tables show strategy names, not labels" : error)
              << "\n";
  }
  const std::string base = std::filesystem::absolute(dir).lexically_normal().string();
  std::vector<RunRecord> runs;
  std::vector<int> rerun;
  for (const Episode& e : matrix.episodes) {
    RunRecord run = RecordOf(e, base);
    std::error_code ec;
    if (!std::filesystem::exists(run.dir + "/summary.json", ec)) {
      run.error = std::filesystem::exists(run.dir, ec) ? "no summary.json (still running, or killed)" : "not run";
    } else {
      Judge(&run, -1);
    }
    if (!run.ok) {
      rerun.push_back(e.index);
      std::cerr << "episode " << e.index << " " << Outcome(run) << "\n";
    }
    runs.push_back(std::move(run));
  }
  std::cout << "collected " << matrix.episodes.size() - rerun.size() << " of " << matrix.episodes.size() << " episodes from "
            << base << "\n";
  if (!rerun.empty()) {
    std::string list;
    for (const int i : rerun) list += (list.empty() ? "" : ",") + std::to_string(i);
    std::cout << "missing or failed: " << rerun.size() << " (indices " << list << "); rerun each with\n"
              << "  save benchmark --task " << base << " --index I\n";
    if (std::filesystem::exists(base + "/sweep.sbatch")) {
      std::cout << "  or, on Slurm: sbatch --array=" << list << " " << base << "/sweep.sbatch\n";
    }
  }
  const bool written = Report(runs, matrix, human_dir, base, no_plots);
  return written && rerun.empty() ? 0 : 1;
}


/* Every flag of `save benchmark`, with its default. */
struct BenchmarkFlags {
  std::string worlds_flag = "all", strategies_flag = "s-ave,ave,frontier", out, human_dir, worlds_dir, oracle_cache;
  std::string grid_flag, emit, task_dir, collect_dir, partition, time_limit, image = "save:latest", claim = "save-sweep";
  int64_t jobs = 2, repeats = 1, max_steps = 200, camera_width = 0, views_per_object = 0, index = -1;
  int64_t task_cpus = 1, task_mem_mib = 0, parallel = 0;
  double budget_sim_s = 0.0, depth_noise_m = 0.0;
  std::string map_profile;   // empty: the episodes' default
  bool no_plots = false;
  sim::WorldOptionFlags world_flags;   // a Gazebo world's --model-path, --stand-in-boxes
};

/* The parser of `save benchmark`'s flags, writing into `f` (which must outlive it). */
FlagParser BenchmarkFlagParser(BenchmarkFlags& f) {
  FlagParser flags("save benchmark",
                   "Runs the exploration matrix: every world x strategy x grid point x repeat as its own\n"
                   "`save explore` process (each with its own servers), --jobs at a time, then writes\n"
                   "DIR/results.csv (one row per episode), DIR/summary.md (per world: final ORI, ORI\n"
                   "achievable, ONI, sim time, views per strategy) and, with gnuplot, DIR/ori_WORLD.png\n"
                   "(ORI over sim time, one curve per strategy, as the paper's Fig. 2) and DIR/overview.png.\n"
                   "Episodes go to DIR/runs/WORLD/STRATEGY/rN (docs/benchmark.md). With --emit it runs\n"
                   "nothing and writes the matrix as a Slurm job array or a Kubernetes Indexed Job instead,\n"
                   "one task per episode; --collect merges their results (docs/deploy.md).");
  flags.AddString("worlds", &f.worlds_flag, "LIST",
                  "comma-separated world names, or 'all' for the paper's five (prof_office, phd_office, apartment_4, "
                  "rococolab, test_apartment_2)");
  flags.AddString("strategies", &f.strategies_flag, "LIST", "comma-separated strategies the planner knows (save strategies lists them; default s-ave,ave,frontier)");
  flags.AddString("out", &f.out, "DIR", "where the results go (required, but with --task and --collect)");
  flags.AddInt("jobs", &f.jobs, "N",
               "episodes run at once (default 2); each one's servers compute on their share of the cores (1 or 2 threads)");
  flags.AddInt("repeats", &f.repeats, "K", "episodes per world and strategy, seeds 1..K (default 1)");
  flags.AddString("grid", &f.grid_flag, "SPEC",
                  "a parameter grid, every combination its own series: 'camera-width=320,640;views-per-object=1,2' "
                  "(any of budget-sim-s, camera-width, depth-noise-m, map-profile, max-steps, views-per-object)");
  flags.AddString("human", &f.human_dir, "DIR", "include the `save teleop` runs found under DIR as the Human baseline");
  flags.AddString("worlds-dir", &f.worlds_dir, "DIR", "world directory, YAML or Gazebo .world/.sdf files (default: " + DefaultWorldsDir() + ")");
  f.world_flags.Add(&flags);
  flags.AddString("oracle-cache", &f.oracle_cache, "DIR",
                  "visibility oracle cache (default: " + DefaultOracleCacheDir() + "; --emit copies the oracles from it "
                  "into DIR/oracle, for the tasks)");
  flags.AddDouble("budget-sim-s", &f.budget_sim_s, "S", "sim-time budget of each episode (default: none)");
  flags.AddInt("max-steps", &f.max_steps, "N", "decisions per episode at most (default 200)");
  flags.AddInt("camera-width", &f.camera_width, "PX", "camera width of every episode (default: the world's, 640)");
  flags.AddDouble("depth-noise-m", &f.depth_noise_m, "M", "depth noise of every episode, so repeats differ (default 0)");
  flags.AddInt("views-per-object", &f.views_per_object, "N",
               "views each episode reaches of an object before moving on, [1, 100] (default 1, as the paper)");
  flags.AddString("map-profile", &f.map_profile, "NAME",
                  "the occupancy model every episode maps with: " + MapProfileNames() + " (default " +
                      DefaultMapProfile() + "; octomap is the paper's)");
  flags.AddBool("no-plots", &f.no_plots, "skip the figures (no gnuplot needed)");
  flags.AddString("emit", &f.emit, "KIND",
                  "write the matrix for a cluster and run nothing: 'slurm' (DIR/sweep.sbatch, a job array) or "
                  "'kubernetes' (DIR/sweep-job.yaml, an Indexed Job); the oracles are computed into DIR/oracle first");
  flags.AddInt("task-cpus", &f.task_cpus, "N", "--emit: CPUs per task, [1, 64] (default 1)");
  flags.AddInt("task-mem-mib", &f.task_mem_mib, "MIB",
               "--emit: memory per task (default: Slurm's own; Kubernetes 512: an apartment_4 episode peaks at 276)");
  flags.AddInt("parallel", &f.parallel, "N", "--emit: tasks at once at most (default: Slurm's choice; Kubernetes 2)");
  flags.AddString("partition", &f.partition, "NAME", "--emit slurm: the partition (default: the cluster's)");
  flags.AddString("time-limit", &f.time_limit, "TIME", "--emit slurm: each task's limit, e.g. 01:00:00 (default: the partition's)");
  flags.AddString("image", &f.image, "IMAGE", "--emit kubernetes: the client image (default save:latest)");
  flags.AddString("volume-claim", &f.claim, "NAME",
                  "--emit kubernetes: the PersistentVolumeClaim holding DIR, mounted at /sweep (default save-sweep)");
  flags.AddString("task", &f.task_dir, "DIR",
                  "run one episode of the sweep in DIR (a cluster task's command): the one --index names, else "
                  "$SLURM_ARRAY_TASK_ID, else $JOB_COMPLETION_INDEX");
  flags.AddInt("index", &f.index, "I", "--task: the episode, from 0");
  flags.AddString("collect", &f.collect_dir, "DIR",
                  "merge the episodes of the sweep (or earlier run) in DIR into its results.csv, summary.md and "
                  "figures, and list what is missing");
  flags.SetEpilog(
      "Example: save benchmark --worlds all --strategies s-ave,ave,frontier --out runs/bench --jobs 2\n"
      "         save benchmark --worlds prof_office --grid camera-width=320,640 --emit slurm --out /shared/sweep\n"
      "Ctrl-C stops the running episodes (their files are written, end_reason INTERRUPTED) and\n"
      "writes the results of what ran; a second Ctrl-C kills them.\n"
      "Exit codes: 0 when every episode ran and the files were written, 1 when an episode or the\n"
      "plotting failed or (--collect) an episode is missing (the rest is still written), 2 on a\n"
      "usage error.\n");
  return flags;
}

/* The usage error of flags that do not go together or lie out of range, or "". */
std::string FlagConflicts(const BenchmarkFlags& f, const FlagParser& flags) {
  if (flags.WasSet("index")) return "--index goes with --task";
  if (f.out.empty()) return "--out is required";
  if (!f.emit.empty() && f.emit != "slurm" && f.emit != "kubernetes") {
    return "--emit must be 'slurm' or 'kubernetes', got '" + f.emit + "'";
  }
  // The job files' flags only with the job file they go into.
  for (const auto& [flag, kind] : std::vector<std::pair<const char*, const char*>>{
           {"task-cpus", ""}, {"task-mem-mib", ""}, {"parallel", ""}, {"partition", "slurm"}, {"time-limit", "slurm"},
           {"image", "kubernetes"}, {"volume-claim", "kubernetes"}}) {
    if (!flags.WasSet(flag)) continue;
    if (f.emit.empty() || (*kind != '\0' && f.emit != kind)) {
      return "--" + std::string(flag) + " goes with --emit " + (*kind ? kind : "slurm or kubernetes");
    }
  }
  // A pod sees the image's worlds, not this machine's directories.
  if (f.emit == "kubernetes" && !f.worlds_dir.empty()) {
    return "--worlds-dir does not go with --emit kubernetes: the pods use the image's worlds";
  }
  if (f.emit == "kubernetes" && (!f.world_flags.model_path.empty() || !f.world_flags.stand_in_boxes.empty() ||
                                 f.world_flags.class_map != sim::kDefaultClassMap)) {
    return "--model-path, --stand-in-boxes and --class-map do not go with --emit kubernetes: the pods use the image's worlds";
  }
  if (f.jobs < 1 || f.jobs > 64) return "--jobs must be in [1, 64]";
  if (f.repeats < 1 || f.repeats > 100) return "--repeats must be in [1, 100]";
  if (f.task_cpus < 1 || f.task_cpus > 64) return "--task-cpus must be in [1, 64]";
  if (f.task_mem_mib != 0 && (f.task_mem_mib < 64 || f.task_mem_mib > 1048576)) {
    return "--task-mem-mib must be in [64, 1048576]";
  }
  if (f.parallel < 0 || f.parallel > 100000) return "--parallel must be in [0, 100000]";
  return "";
}

/* The matrix the flags describe, its strategies checked against the planner's. False
   with the usage error in `error`, or with `error` empty when the planner could not be
   asked (said on stderr). */
bool MatrixOfFlags(const BenchmarkFlags& f, const FlagParser& flags, Matrix* matrix, std::string* error) {
  MatrixSettings settings;
  settings.worlds = f.worlds_flag == "all" ? kPaperWorlds : SplitList(f.worlds_flag);
  settings.strategies = SplitList(f.strategies_flag);
  settings.repeats = static_cast<int>(f.repeats);
  settings.worlds_dir = f.worlds_dir.empty() ? "" : std::filesystem::absolute(f.worlds_dir).lexically_normal().string();
  sim::WorldLoadOptions world_options;
  if (!f.world_flags.Parse(&world_options, error)) return false;
  for (const std::string& dir : world_options.model_path) settings.model_path += (settings.model_path.empty() ? "" : ":") + dir;
  settings.stand_in_boxes = world_options.stand_in_boxes;
  if (f.world_flags.class_map != sim::kDefaultClassMap) settings.class_map = world_options.class_map.empty() ? "none" : world_options.class_map;
  if (!ParseGrid(f.grid_flag, &settings.grid, error)) return false;
  // The pass-through flags: max-steps always (its default is the benchmark's), the others
  // when given. Each is checked as a grid value would be.
  const auto pass = [&](const char* name, const std::string& value) { settings.common.emplace_back(name, value); };
  const bool steps_in_grid = std::any_of(settings.grid.begin(), settings.grid.end(),
                                         [](const auto& axis) { return axis.first == "max-steps"; });
  if (flags.WasSet("max-steps") || !steps_in_grid) pass("max-steps", std::to_string(f.max_steps));
  if (flags.WasSet("budget-sim-s")) pass("budget-sim-s", FlagText(f.budget_sim_s));
  if (flags.WasSet("camera-width")) pass("camera-width", std::to_string(f.camera_width));
  if (flags.WasSet("depth-noise-m")) pass("depth-noise-m", FlagText(f.depth_noise_m));
  if (flags.WasSet("views-per-object")) pass("views-per-object", std::to_string(f.views_per_object));
  if (flags.WasSet("map-profile")) pass("map-profile", f.map_profile);
  for (const auto& [name, value] : settings.common) {
    if (!CheckEpisodeFlag(name, value, error)) return false;
  }
  if (!BuildMatrix(settings, matrix, error)) return false;
  return CheckStrategies(settings.strategies, error);   // last: it starts a planner to ask
}

/* Every world's visibility oracle, from the usual cache (computed there when missing),
   so the episodes find it cached; a sweep (--emit) gets a copy of each in base/oracle,
   where its tasks read it. False (said on stderr) when one cannot be had. */
bool PrepareOracles(const Matrix& matrix, const BenchmarkFlags& f, const std::string& base, bool live) {
  const std::string cache_dir = std::filesystem::absolute(f.oracle_cache.empty() ? DefaultOracleCacheDir() : f.oracle_cache)
                                    .lexically_normal()
                                    .string();
  const std::string sweep_cache = base + "/oracle";
  const std::string& emit = f.emit;
  const std::string& worlds_dir = f.worlds_dir;
  std::string error;
  std::error_code ec;
  for (const std::string& world : matrix.settings.worlds) {
    OracleRequest request;
    request.world = world;
    request.worlds_dir = worlds_dir;
    request.cache_dir = cache_dir;
    std::string options_error;
    f.world_flags.Parse(&request.world_options, &options_error);   // checked with the matrix's flags
    OracleAnswer answer;
    const auto progress = [&](uint64_t done, uint64_t total) {
      if (live) std::cerr << "\rvisibility oracle of " << world << ": pose " << done << " / " << total << std::flush;
    };
    if (!LoadOrComputeOracle(request, progress, &answer, &error)) {
      std::cerr << (live ? "\n" : "") << "save benchmark: " << error << "\n";
      return false;   // an unknown world or a world file that does not load: its episodes could not run
    }
    if (!answer.cache_warning.empty()) {
      std::cerr << (live ? "\n" : "") << "save benchmark: " << answer.cache_warning << "; each episode computes it again\n";
    }
    if (!answer.from_cache) {
      std::cerr << (live ? "\n" : "") << "visibility oracle of " << world << ": " << std::fixed << std::setprecision(1)
                << answer.seconds << " s (cached in " << answer.cache_path << ")\n";
    }
    if (!emit.empty()) {
      // A copy for the sweep's tasks; where the cache could not keep it, computed there.
      std::filesystem::create_directories(sweep_cache, ec);
      const std::string copy = sweep_cache + "/" + std::filesystem::path(answer.cache_path).filename().string();
      if (answer.cache_warning.empty() && !ec &&
          std::filesystem::copy_file(answer.cache_path, copy, std::filesystem::copy_options::overwrite_existing, ec)) {
        continue;
      }
      request.cache_dir = sweep_cache;
      if (!LoadOrComputeOracle(request, progress, &answer, &error) || !answer.cache_warning.empty()) {
        std::cerr << (live ? "\n" : "") << "save benchmark: cannot keep the oracle of " << world << " in " << sweep_cache
                  << ": " << (error.empty() ? answer.cache_warning : error) << "\n";
        return false;
      }
    }
  }
  return true;
}

/* Writes the sweep's job file (a Slurm job array or a Kubernetes Indexed Job) and says how
   to submit it; the exit code. */
int EmitSweep(const Matrix& matrix, const BenchmarkFlags& f, const SlurmOptions& slurm, const std::string& base) {
  const std::string& emit = f.emit;
  std::error_code ec;
  const std::string path = base + (emit == "slurm" ? "/sweep.sbatch" : "/sweep-job.yaml");
  std::string text;
  if (emit == "slurm") {
    text = SlurmArrayScript(matrix, slurm);
    std::filesystem::create_directories(base + "/logs", ec);
  } else {
    KubernetesOptions k8s;
    k8s.image = f.image;
    k8s.claim = f.claim;
    k8s.cpus_per_task = static_cast<int>(f.task_cpus);
    if (f.task_mem_mib > 0) k8s.mem_mib = static_cast<int>(f.task_mem_mib);
    if (f.parallel > 0) k8s.parallelism = static_cast<int>(f.parallel);
    text = KubernetesIndexedJob(matrix, k8s);
  }
  std::ofstream file(path, std::ios::trunc);
  file << text;
  if (!file.flush()) {
    std::cerr << "save benchmark: cannot write " << path << "\n";
    return 1;
  }
  file.close();
  if (emit == "slurm") std::filesystem::permissions(path, std::filesystem::perms::owner_exec, std::filesystem::perm_options::add, ec);
  std::cout << "sweep of " << matrix.episodes.size() << " episodes: " << base << "/sweep.tsv\n"
            << (emit == "slurm" ? "job array: " : "indexed job: ") << path << "\n"
            << (emit == "slurm" ? "submit:     sbatch " + path
                                : "submit:     kubectl apply -f " + path + "  (with " + base +
                                      " on the volume claim '" + f.claim + "')")
            << "\nthen:       save benchmark --collect " << base << "\n";
  return 0;
}

/* What became of a run of the episodes. */
struct RunOutcome {
  std::vector<RunRecord> runs;   // those that ran (or failed to start)
  size_t finished = 0, failed = 0;
  bool stopping = false;         // stopped on request
};

/* Runs the matrix's episodes as `save explore` processes, `jobs` at a time, with a
   progress bar on a terminal; Ctrl-C stops them (a second one kills them). */
RunOutcome RunEpisodes(const Matrix& matrix, const std::string& base, int64_t jobs, bool live,
                       const std::function<double()>& elapsed) {
  std::error_code ec;
  std::string error;
  std::vector<Job> queue;
  for (const Episode& e : matrix.episodes) {
    Job job;
    job.episode = &e;
    job.run = RecordOf(e, base);
    queue.push_back(std::move(job));
  }
  // Each episode's servers compute on its share of the cores among those run at once.
  const int compute_threads = EpisodeComputeThreads(
      std::thread::hardware_concurrency(), static_cast<int>(std::min<size_t>(static_cast<size_t>(jobs), queue.size())));
  CatchStopSignals();

  const std::string save_binary = ExecutableDir() + "/save";
  size_t next = 0, running = 0, finished = 0, failed = 0;
  bool stopping = false;
  const auto describe_running = [&] {
    std::string names;
    for (const Job& j : queue) {
      if (j.pid > 0 && !j.done) names += (names.empty() ? "" : ", ") + j.run.world + "/" + j.run.strategy;
    }
    return names;
  };
  const auto draw = [&] {
    if (!live) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * finished / queue.size());
    std::cerr << "\r\033[K[" << std::string(filled, '#') << std::string(kWidth - filled, '-') << "] " << finished << "/"
              << queue.size() << "  " << Clock(elapsed()) << "  " << describe_running() << std::flush;
  };
  std::chrono::steady_clock::time_point stop_sent;
  bool killed = false;
  while (finished < queue.size()) {
    if (!stopping && TakeStopRequest()) {
      stopping = true;
      stop_sent = std::chrono::steady_clock::now();
      for (Job& j : queue) {
        if (j.pid > 0 && !j.done) ::kill(j.pid, SIGTERM);   // each writes its files, INTERRUPTED
      }
      std::cerr << (live ? "\n" : "") << "stopping the running episodes (Ctrl-C again to kill them)\n";
    }
    if (stopping && !killed && (TakeStopRequest() || std::chrono::steady_clock::now() - stop_sent > std::chrono::seconds(60))) {
      killed = true;   // a second Ctrl-C, or a child that does not stop
      for (Job& j : queue) {
        if (j.pid > 0 && !j.done) ::kill(-j.pid, SIGKILL);   // its servers follow: their death signal is SIGKILL
      }
    }
    while (!stopping && running < static_cast<size_t>(jobs) && next < queue.size()) {
      Job& job = queue[next++];
      // A fresh directory: files of an earlier benchmark must not pass for this episode's.
      std::filesystem::remove_all(job.run.dir, ec);
      std::filesystem::create_directories(job.run.dir, ec);
      std::vector<std::string> args = EpisodeArgs(matrix, *job.episode, base, compute_threads);
      args.insert(args.begin(), save_binary);
      job.pid = SpawnProcess(args, job.run.dir + "/explore.log", "", &error);
      if (job.pid < 0) {
        job.done = true;
        job.run.error = error;
        ++finished;
        ++failed;
        continue;
      }
      ++running;
    }
    if (stopping && running == 0) break;
    draw();
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    for (Job& j : queue) {
      if (j.pid != pid || j.done) continue;
      j.done = true;
      j.exit_code = DecodeExitStatus(status);
      --running;
      ++finished;
      Judge(&j.run, j.exit_code);
      if (!j.run.ok) ++failed;
      if (live) std::cerr << "\r\033[K";
      std::cerr << "[" << finished << "/" << queue.size() << "] " << Outcome(j.run) << "\n";
    }
  }
  if (live) std::cerr << "\r\033[K";

  RunOutcome outcome;
  for (const Job& j : queue) {
    if (j.pid > 0 || !j.run.error.empty()) outcome.runs.push_back(j.run);
  }
  outcome.finished = finished;
  outcome.failed = failed;
  outcome.stopping = stopping;
  return outcome;
}

}  // namespace

int RunBenchmark(int argc, const char* const* argv) {
  BenchmarkFlags f;
  FlagParser flags = BenchmarkFlagParser(f);
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (!f.task_dir.empty() || !f.collect_dir.empty()) {
    if (!f.task_dir.empty() && !f.collect_dir.empty()) return flags.UsageError("--task and --collect exclude each other");
    for (const char* matrix_flag : {"out", "worlds", "strategies", "repeats", "grid", "emit", "jobs", "worlds-dir",
                                    "oracle-cache", "budget-sim-s", "max-steps", "camera-width", "depth-noise-m",
                                    "views-per-object", "map-profile", "model-path", "stand-in-boxes", "class-map"}) {
      if (flags.WasSet(matrix_flag)) {
        return flags.UsageError("--" + std::string(matrix_flag) + " does not go with --" +
                                (f.task_dir.empty() ? "collect" : "task") + ": DIR/sweep.tsv holds the matrix");
      }
    }
    if (!f.collect_dir.empty() && flags.WasSet("index")) return flags.UsageError("--index goes with --task, not --collect");
    if (!f.task_dir.empty()) return RunTask(f.task_dir, f.index, flags.WasSet("index"));
    return Collect(f.collect_dir, f.human_dir, f.no_plots);
  }
  if (const std::string conflict = FlagConflicts(f, flags); !conflict.empty()) return flags.UsageError(conflict);
  Matrix matrix;
  std::string error;
  if (!MatrixOfFlags(f, flags, &matrix, &error)) {
    if (!error.empty()) return flags.UsageError(error);
    return 1;
  }

  std::error_code ec;
  std::filesystem::create_directories(f.out, ec);
  if (ec) {
    std::cerr << "save benchmark: cannot create " << f.out << ": " << ec.message() << "\n";
    return 1;
  }
  const std::string base = std::filesystem::absolute(f.out).lexically_normal().string();
  // A sweep's collect reads whatever lies under runs/: an earlier run's episodes there
  // would pass for this sweep's.
  if (!f.emit.empty() && std::filesystem::exists(base + "/runs", ec)) {
    std::cerr << "save benchmark: " << base << "/runs exists (an earlier run's episodes): emit into a new directory, "
              << "or remove it first\n";
    return 1;
  }
  SlurmOptions slurm;
  if (f.emit == "slurm") {
    slurm.save_binary = ExecutableDir() + "/save";
    slurm.base_dir = base;
    slurm.cpus_per_task = static_cast<int>(f.task_cpus);
    slurm.max_parallel = static_cast<int>(f.parallel);
    slurm.partition = f.partition;
    slurm.time_limit = f.time_limit;
    slurm.mem_mib = static_cast<int>(f.task_mem_mib);
    if (!CheckSlurmOptions(slurm, matrix.episodes.size(), &error)) return flags.UsageError(error);
  }
  // A cluster's tasks read the oracles from the sweep directory, filled here once; a
  // local run keeps its cache where it always has.
  matrix.settings.oracle_cache =
      !f.emit.empty() ? "oracle"
                      : std::filesystem::absolute(f.oracle_cache.empty() ? DefaultOracleCacheDir() : f.oracle_cache)
                            .lexically_normal()
                            .string();
  const bool live = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (!PrepareOracles(matrix, f, base, live)) return 1;
  // Every run leaves its matrix behind, so any of its episodes can be rerun alone
  // (`--task DIR --index I`) and the whole collected again.
  if (!WriteSweepFile(matrix, base + "/sweep.tsv", &error)) {
    std::cerr << "save benchmark: " << error << "\n";
    return 1;
  }
  if (!f.emit.empty()) return EmitSweep(matrix, f, slurm, base);

  const RunOutcome ran = RunEpisodes(matrix, base, f.jobs, live, elapsed);
  std::cout << "ran " << ran.finished << " of " << matrix.episodes.size() << " episodes in " << Clock(elapsed())
            << (ran.failed ? ", " : "") << (ran.failed ? std::to_string(ran.failed) + " failed" : "")
            << (ran.stopping ? " (stopped on request)" : "") << "\n";
  const bool written = Report(ran.runs, matrix, f.human_dir, base, f.no_plots);
  return ran.failed == 0 && written && !ran.stopping ? 0 : 1;
}

}  // namespace save::client
