// RunGnuplot, the one place that runs gnuplot, and DrawFigures (save benchmark, save explore
// --plot).
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "client/benchmark.h"
#include "client/episode_map.h"
#include "client/server_process.h"

namespace save::client {

bool RunGnuplot(const std::string& script, const std::string& log, const std::string& cwd, std::string* error) {
  std::string spawn_error;
  // Absolute: the child runs in `cwd`, where a relative path would no longer resolve.
  const std::string absolute = std::filesystem::absolute(script).string();
  const pid_t pid = SpawnProcess({"/usr/bin/env", "gnuplot", absolute}, log, cwd, &spawn_error);
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || DecodeExitStatus(status) != 0) {
    *error = "gnuplot failed on " + script + " (see " + log + "; scripts/bootstrap installs gnuplot-nox)";
    return false;
  }
  return true;
}

bool DrawFigures(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                 const std::vector<std::string>& strategies, const std::string& base_dir, bool with_overview,
                 std::vector<std::string>* pngs, std::string* error) {
  std::string bars;
  const std::vector<PlotScript> scripts = PlotScripts(runs, worlds, strategies, base_dir, &bars);
  std::error_code ec;
  std::filesystem::create_directories(base_dir + "/plots", ec);
  if (with_overview) std::ofstream(base_dir + "/plots/final_ori.dat") << bars;
  bool ok = true;
  for (const PlotScript& p : scripts) {
    if (!with_overview && p.name == "overview") continue;
    const std::string script = base_dir + "/plots/" + p.name + ".gp";
    std::ofstream(script) << p.text;
    std::string failed;
    if (!RunGnuplot(script, base_dir + "/plots/" + p.name + ".log", base_dir, &failed)) {
      if (ok) *error = failed;
      ok = false;
      continue;
    }
    pngs->push_back(base_dir + "/" + p.output);
  }
  // Each episode's map.png, from the files it wrote (older runs have none); the Human
  // runs' directories are --human's input, left as they are.
  for (const RunRecord& run : runs) {
    if (run.strategy == "human" || !std::filesystem::exists(std::filesystem::path(run.dir) / "map" / "map.gp")) continue;
    std::string failed;
    if (!DrawEpisodeMap(run.dir, &failed)) {
      if (ok) *error = failed;
      ok = false;
      continue;
    }
    pngs->push_back(run.dir + "/map.png");
  }
  return ok;
}

}  // namespace save::client
