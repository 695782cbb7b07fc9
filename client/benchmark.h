// What `save benchmark` makes of finished episodes, with no gRPC in it: reading their
// summary.json files, results.csv, summary.md and the gnuplot scripts of the
// ORI-over-time figures (docs/benchmark.md); DrawFigures (client/figures.cc) runs gnuplot.
//
//   std::vector<RunRecord> runs = ...;   // one per episode directory
//   WriteResultsCsv(runs, "out/results.csv", &error);
//   WriteSummaryMarkdown(runs, worlds, strategies, "out/summary.md", &error);
//   for (const PlotScript& p : PlotScripts(runs, worlds, strategies)) ... // run gnuplot on p.text
#pragma once

#include <map>
#include <string>
#include <vector>

namespace save::client {

/* One episode: where its files are and its summary.json, key -> value text (strings
   unquoted, null as "null"). `ok` is false when the summary could not be read. */
struct RunRecord {
  std::string world, strategy;
  int repeat = 1;
  std::string dir;   // holds timeline.csv and summary.json
  bool ok = false;
  std::string error;
  std::map<std::string, std::string> summary;

  double Number(const std::string& key, double fallback = -1.0) const;
};

/* Reads a flat JSON object of strings, numbers and nulls (what WriteEpisodeFiles writes).
   False with `error` when the file is missing or not such an object. */
bool ReadFlatJson(const std::string& path, std::map<std::string, std::string>* fields, std::string* error);

/* Fills `run.summary`/`ok`/`error` from run.dir/summary.json. */
void LoadRun(RunRecord* run);

/* Every directory under `dir` (recursively) holding a summary.json whose strategy is
   "human" (written by `save teleop`), as records with repeat numbers per world. */
std::vector<RunRecord> FindHumanRuns(const std::string& dir, std::string* error);

/* The display name of a strategy in tables and figures: its label in the planner's
   listing (S-AvE, AVE, FE), as SetStrategyLabels was given it, "Human" for teleop runs,
   else the name itself; a grid's series "s-ave@camera-width=320" is
   "S-AvE camera-width=320". */
std::string StrategyLabel(const std::string& strategy);
/* The labels by strategy name (client/strategies.h: UseStrategyLabels); set once by a
   command before it reports. */
void SetStrategyLabels(std::map<std::string, std::string> labels);

/* The compute threads each episode's servers get when `jobs` episodes share `cores`: their
   share, at least 1 and at most 2 (the servers' own default). Side by side, two processes
   that each want both cores take turns on them: on 2 cores, 2 jobs ran 12 % faster with
   1 thread each. */
int EpisodeComputeThreads(unsigned cores, int jobs);

/* One row per episode: world, strategy, params (a grid point, "" without one), repeat,
   the summary's numbers, the speed (sim time / wall time) and the directory. */
bool WriteResultsCsv(const std::vector<RunRecord>& runs, const std::string& path, std::string* error);

/* Per world a table with a row per strategy: runs, final ORI (mean, and min-max over
   repeats), ORI achievable, ONI, sim time, views, wall time and speed; then the final ORI
   of every world and strategy side by side, marking where S-AvE is not the best. */
bool WriteSummaryMarkdown(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                          const std::vector<std::string>& strategies, const std::string& path, std::string* error);

struct PlotScript {
  std::string name;     // "ori_WORLD" or "overview"
  std::string output;   // the PNG it writes, relative to the benchmark directory
  std::string text;     // the gnuplot script; paths relative to the benchmark directory
};

/* A figure per world (ORI over sim time, one curve per episode, coloured by strategy, as
   the paper's Fig. 2) and one overview: every world's curves in a grid and the final ORI
   per world and strategy as bars. `final_ori_data` receives the bars' data file text
   (written as plots/final_ori.dat). Run directories are made relative to `base_dir`, where
   gnuplot runs. */
std::vector<PlotScript> PlotScripts(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                                    const std::vector<std::string>& strategies, const std::string& base_dir,
                                    std::string* final_ori_data);

/* `s` as a gnuplot single-quoted string (a quote doubled). */
std::string Quote(const std::string& s);

/* Runs gnuplot on `script` in `cwd`, its output in `log`. False with `error` when it cannot
   start or fails. */
bool RunGnuplot(const std::string& script, const std::string& log, const std::string& cwd, std::string* error);

/* Writes the scripts under base_dir/plots/ and runs gnuplot on each in base_dir; the PNGs
   land in base_dir. `with_overview` false draws the per-world figures only. False with
   `error` naming the failed script (the others are still drawn); `pngs` gets the paths of
   the figures drawn. */
bool DrawFigures(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                 const std::vector<std::string>& strategies, const std::string& base_dir, bool with_overview,
                 std::vector<std::string>* pngs, std::string* error);

}  // namespace save::client
