#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "client/benchmark.h"
#include "client/commands.h"
#include "client/oracle.h"
#include "client/server_process.h"
#include "common/flags.h"

namespace save::client {
namespace {

const std::vector<std::string> kPaperWorlds = {"prof_office", "phd_office", "apartment_4", "rococolab", "test_apartment_2"};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string Clock(double seconds) {
  const int s = static_cast<int>(seconds);
  std::ostringstream out;
  out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
  return out.str();
}

struct Job {
  RunRecord run;
  pid_t pid = -1;
  int exit_code = -1;
  bool done = false;
};

}  // namespace

int RunBenchmark(int argc, const char* const* argv) {
  std::string worlds_flag = "all", strategies_flag = "s-ave,ave,frontier", out, human_dir, worlds_dir, oracle_cache;
  int64_t jobs = 2, repeats = 1, max_steps = 200, camera_width = 0, views_per_object = 0;
  double budget_sim_s = 0.0, depth_noise_m = 0.0;
  bool no_plots = false;
  FlagParser flags("save benchmark",
                   "Runs the exploration matrix: every world x strategy x repeat as its own `save explore`\n"
                   "process (each with its own servers), --jobs at a time, then writes DIR/results.csv\n"
                   "(one row per episode), DIR/summary.md (per world: final ORI, ORI achievable, ONI,\n"
                   "sim time, views per strategy) and, with gnuplot, DIR/ori_WORLD.png (ORI over sim\n"
                   "time, one curve per strategy, as the paper's Fig. 2) and DIR/overview.png.\n"
                   "Episodes go to DIR/runs/WORLD/STRATEGY/rN (docs/benchmark.md).");
  flags.AddString("worlds", &worlds_flag, "LIST",
                  "comma-separated world names, or 'all' for the paper's five (prof_office, phd_office, apartment_4, "
                  "rococolab, test_apartment_2)");
  flags.AddString("strategies", &strategies_flag, "LIST", "comma-separated: s-ave, ave, frontier (default all three)");
  flags.AddString("out", &out, "DIR", "where the results go (required)");
  flags.AddInt("jobs", &jobs, "N",
               "episodes run at once (default 2); each one's servers compute on their share of the cores (1 or 2 threads)");
  flags.AddInt("repeats", &repeats, "K", "episodes per world and strategy, seeds 1..K (default 1)");
  flags.AddString("human", &human_dir, "DIR", "include the `save teleop` runs found under DIR as the Human baseline");
  flags.AddString("worlds-dir", &worlds_dir, "DIR", "world directory (default: " + DefaultWorldsDir() + ")");
  flags.AddString("oracle-cache", &oracle_cache, "DIR", "visibility oracle cache (default: " + DefaultOracleCacheDir() + ")");
  flags.AddDouble("budget-sim-s", &budget_sim_s, "S", "sim-time budget of each episode (default: none)");
  flags.AddInt("max-steps", &max_steps, "N", "decisions per episode at most (default 200)");
  flags.AddInt("camera-width", &camera_width, "PX", "camera width of every episode (default: the world's, 640)");
  flags.AddDouble("depth-noise-m", &depth_noise_m, "M", "depth noise of every episode, so repeats differ (default 0)");
  flags.AddInt("views-per-object", &views_per_object, "N",
               "views each episode reaches of an object before moving on, [1, 100] (default 1, as the paper)");
  flags.AddBool("no-plots", &no_plots, "skip the figures (no gnuplot needed)");
  flags.SetEpilog(
      "Example: save benchmark --worlds all --strategies s-ave,ave,frontier --out runs/bench --jobs 2\n"
      "Ctrl-C stops the running episodes (their files are written, end_reason INTERRUPTED) and\n"
      "writes the results of what ran; a second Ctrl-C kills them.\n"
      "Exit codes: 0 when every episode ran and the files were written, 1 when an episode or the\n"
      "plotting failed (the rest is still written), 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (out.empty()) return flags.UsageError("--out is required");
  const std::vector<std::string> worlds = worlds_flag == "all" ? kPaperWorlds : SplitList(worlds_flag);
  const std::vector<std::string> strategies = SplitList(strategies_flag);
  if (worlds.empty()) return flags.UsageError("--worlds names no world");
  if (strategies.empty()) return flags.UsageError("--strategies names no strategy");
  for (const std::string& s : strategies) {
    if (s != "s-ave" && s != "ave" && s != "frontier") return flags.UsageError("--strategies: unknown strategy '" + s + "'");
  }
  // A name twice would give two episodes one directory.
  for (const auto* list : {&worlds, &strategies}) {
    for (size_t i = 0; i < list->size(); ++i) {
      if (std::find(list->begin(), list->begin() + i, (*list)[i]) != list->begin() + i) {
        return flags.UsageError(std::string(list == &worlds ? "--worlds" : "--strategies") + " names '" + (*list)[i] + "' twice");
      }
    }
  }
  if (jobs < 1 || jobs > 64) return flags.UsageError("--jobs must be in [1, 64]");
  if (repeats < 1 || repeats > 100) return flags.UsageError("--repeats must be in [1, 100]");
  if (max_steps < 1 || max_steps > 100000) return flags.UsageError("--max-steps must be in [1, 100000]");
  if (!(budget_sim_s >= 0.0 && budget_sim_s <= 1e7)) return flags.UsageError("--budget-sim-s must be in [0, 1e7]");
  if (camera_width != 0 && (camera_width < 64 || camera_width > 1920)) return flags.UsageError("--camera-width must be in [64, 1920]");
  if (!(depth_noise_m >= 0.0 && depth_noise_m <= 0.5)) return flags.UsageError("--depth-noise-m must be in [0, 0.5]");
  if (views_per_object != 0 && (views_per_object < 1 || views_per_object > 100)) {
    return flags.UsageError("--views-per-object must be in [1, 100]");
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::cerr << "save benchmark: cannot create " << out << ": " << ec.message() << "\n";
    return 1;
  }
  const std::string base = std::filesystem::absolute(out).lexically_normal().string();
  if (oracle_cache.empty()) oracle_cache = DefaultOracleCacheDir();
  const bool live = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // The oracle of each world first, here: the episodes then find it cached.
  for (const std::string& world : worlds) {
    OracleRequest request;
    request.world = world;
    request.worlds_dir = worlds_dir;
    request.cache_dir = oracle_cache;
    OracleAnswer answer;
    std::string error;
    const auto progress = [&](uint64_t done, uint64_t total) {
      if (live) std::cerr << "\rvisibility oracle of " << world << ": pose " << done << " / " << total << std::flush;
    };
    if (!LoadOrComputeOracle(request, progress, &answer, &error)) {
      std::cerr << (live ? "\n" : "") << "save benchmark: " << error << "\n";
      return 1;   // an unknown world or a world file that does not load: its episodes could not run
    }
    if (!answer.cache_warning.empty()) {
      std::cerr << (live ? "\n" : "") << "save benchmark: " << answer.cache_warning << "; each episode computes it again\n";
    }
    if (!answer.from_cache) {
      std::cerr << (live ? "\n" : "") << "visibility oracle of " << world << ": " << std::fixed << std::setprecision(1)
                << answer.seconds << " s (cached in " << answer.cache_path << ")\n";
    }
  }

  std::vector<Job> matrix;
  for (const std::string& world : worlds) {
    for (const std::string& strategy : strategies) {
      for (int k = 1; k <= repeats; ++k) {
        Job job;
        job.run.world = world;
        job.run.strategy = strategy;
        job.run.repeat = k;
        job.run.dir = base + "/runs/" + world + "/" + strategy + "/r" + std::to_string(k);
        matrix.push_back(std::move(job));
      }
    }
  }
  // Each episode's servers compute on its share of the cores among those run at once.
  const int compute_threads = EpisodeComputeThreads(
      std::thread::hardware_concurrency(), static_cast<int>(std::min<size_t>(static_cast<size_t>(jobs), matrix.size())));
  CatchStopSignals();

  const std::string save_binary = ExecutableDir() + "/save";
  size_t next = 0, running = 0, finished = 0, failed = 0;
  bool stopping = false;
  const auto describe_running = [&] {
    std::string names;
    for (const Job& j : matrix) {
      if (j.pid > 0 && !j.done) names += (names.empty() ? "" : ", ") + j.run.world + "/" + j.run.strategy;
    }
    return names;
  };
  const auto draw = [&] {
    if (!live) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * finished / matrix.size());
    std::cerr << "\r\033[K[" << std::string(filled, '#') << std::string(kWidth - filled, '-') << "] " << finished << "/"
              << matrix.size() << "  " << Clock(elapsed()) << "  " << describe_running() << std::flush;
  };
  std::chrono::steady_clock::time_point stop_sent;
  bool killed = false;
  while (finished < matrix.size()) {
    if (!stopping && TakeStopRequest()) {
      stopping = true;
      stop_sent = std::chrono::steady_clock::now();
      for (Job& j : matrix) {
        if (j.pid > 0 && !j.done) ::kill(j.pid, SIGTERM);   // each writes its files, INTERRUPTED
      }
      std::cerr << (live ? "\n" : "") << "stopping the running episodes (Ctrl-C again to kill them)\n";
    }
    if (stopping && !killed && (TakeStopRequest() || std::chrono::steady_clock::now() - stop_sent > std::chrono::seconds(60))) {
      killed = true;   // a second Ctrl-C, or a child that does not stop
      for (Job& j : matrix) {
        if (j.pid > 0 && !j.done) ::kill(-j.pid, SIGKILL);   // its servers follow: their death signal is SIGKILL
      }
    }
    while (!stopping && running < static_cast<size_t>(jobs) && next < matrix.size()) {
      Job& job = matrix[next++];
      // A fresh directory: files of an earlier benchmark must not pass for this episode's.
      std::filesystem::remove_all(job.run.dir, ec);
      std::filesystem::create_directories(job.run.dir, ec);
      std::vector<std::string> args = {save_binary, "explore", "--world", job.run.world, "--strategy", job.run.strategy, "--out",
                                       job.run.dir, "--seed", std::to_string(job.run.repeat), "--max-steps",
                                       std::to_string(max_steps), "--oracle-cache", oracle_cache};
      if (!worlds_dir.empty()) args.insert(args.end(), {"--worlds", worlds_dir});
      if (budget_sim_s > 0) args.insert(args.end(), {"--budget-sim-s", std::to_string(budget_sim_s)});
      if (camera_width > 0) args.insert(args.end(), {"--camera-width", std::to_string(camera_width)});
      if (depth_noise_m > 0) args.insert(args.end(), {"--depth-noise-m", std::to_string(depth_noise_m)});
      if (views_per_object > 0) args.insert(args.end(), {"--views-per-object", std::to_string(views_per_object)});
      args.insert(args.end(), {"--compute-threads", std::to_string(compute_threads)});
      std::string error;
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
    for (Job& j : matrix) {
      if (j.pid != pid || j.done) continue;
      j.done = true;
      j.exit_code = DecodeExitStatus(status);
      --running;
      ++finished;
      LoadRun(&j.run);
      // Only episodes that ran to their end count in the tables and figures.
      const std::string end = j.run.ok ? j.run.summary["end_reason"] : "";
      if (j.exit_code != 0 || !j.run.ok || end == "ERROR" || end == "INTERRUPTED") {
        ++failed;
        if (j.run.ok) j.run.error = "save explore exited with " + std::to_string(j.exit_code) + ", end_reason " + end;
        if (j.run.error.empty()) j.run.error = "save explore exited with " + std::to_string(j.exit_code);
        j.run.ok = false;
      }
      std::ostringstream line;
      line << "[" << finished << "/" << matrix.size() << "] " << j.run.world << " " << StrategyLabel(j.run.strategy) << " r"
           << j.run.repeat << ": ";
      if (j.run.ok) {
        const double sim = j.run.Number("sim_time_s"), wall = j.run.Number("wall_time_s");
        line << std::fixed << std::setprecision(3) << "ORI " << j.run.Number("ori") << ", ONI " << j.run.Number("oni")
             << std::setprecision(0) << ", sim " << sim << " s in " << std::setprecision(1) << wall << " s ("
             << (wall > 0 ? sim / wall : 0.0) << "x), " << j.run.summary["end_reason"];
      } else {
        line << "FAILED (" << j.run.error << "; log " << j.run.dir << "/explore.log)";
      }
      if (live) std::cerr << "\r\033[K";
      std::cerr << line.str() << "\n";
    }
  }
  if (live) std::cerr << "\r\033[K";

  std::vector<RunRecord> runs;
  for (const Job& j : matrix) {
    if (j.pid > 0 || !j.run.error.empty()) runs.push_back(j.run);
  }
  std::vector<std::string> shown = strategies;
  if (!human_dir.empty()) {
    std::string error;
    std::vector<RunRecord> human = FindHumanRuns(human_dir, &error);
    if (!error.empty()) std::cerr << "save benchmark: --human: " << error << "\n";
    std::cerr << "human runs from " << human_dir << ": " << human.size() << "\n";
    if (!human.empty()) shown.push_back("human");
    runs.insert(runs.end(), human.begin(), human.end());
  }
  std::string error;
  if (!WriteResultsCsv(runs, base + "/results.csv", &error) ||
      !WriteSummaryMarkdown(runs, worlds, shown, base + "/summary.md", &error)) {
    std::cerr << "save benchmark: " << error << "\n";
    return 1;
  }
  bool plots_ok = true;
  std::vector<std::string> figures;
  if (!no_plots && !DrawFigures(runs, worlds, shown, base, true, &figures, &error)) {
    std::cerr << "save benchmark: " << error << "\n";
    plots_ok = false;
  }
  std::cout << "ran " << finished << " of " << matrix.size() << " episodes in " << Clock(elapsed()) << (failed ? ", " : "")
            << (failed ? std::to_string(failed) + " failed" : "") << (stopping ? " (stopped on request)" : "") << "\n"
            << "results: " << base << "/results.csv\nsummary: " << base << "/summary.md\n";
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
  return failed == 0 && plots_ok && !stopping ? 0 : 1;
}

}  // namespace save::client
