#include "client/benchmark.h"

#include "client/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace save::client {
namespace {

const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string Colour(const std::vector<std::string>& strategies, const std::string& strategy) {
  const auto it = std::find(strategies.begin(), strategies.end(), strategy);
  const size_t i = it == strategies.end() ? strategies.size() : static_cast<size_t>(it - strategies.begin());
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

std::vector<const RunRecord*> Select(const std::vector<RunRecord>& runs, const std::string& world, const std::string& strategy) {
  std::vector<const RunRecord*> out;
  for (const RunRecord& r : runs) {
    if (r.ok && r.world == world && r.strategy == strategy) out.push_back(&r);
  }
  return out;
}

struct Stats {
  int n = 0;
  double mean = 0, min = 0, max = 0;
};

Stats Of(const std::vector<const RunRecord*>& runs, const std::string& key) {
  Stats s;
  for (const RunRecord* r : runs) {
    const double v = r->Number(key, std::nan(""));
    if (std::isnan(v)) continue;
    s.min = s.n == 0 ? v : std::min(s.min, v);
    s.max = s.n == 0 ? v : std::max(s.max, v);
    s.mean += v;
    ++s.n;
  }
  if (s.n > 0) s.mean /= s.n;
  return s;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string Cell(const Stats& s, int digits) {
  if (s.n == 0) return "–";
  std::string text = Fixed(s.mean, digits);
  if (s.n > 1 && s.max > s.min) text += " (" + Fixed(s.min, digits) + "–" + Fixed(s.max, digits) + ")";
  return text;
}

}  // namespace

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double RunRecord::Number(const std::string& key, double fallback) const {
  const auto it = summary.find(key);
  if (it == summary.end() || it->second == "null" || it->second.empty()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : fallback;
}

bool ReadFlatJson(const std::string& path, std::map<std::string, std::string>* fields, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  size_t i = 0;
  const auto skip = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  const auto string_at = [&](std::string* out) {
    if (i >= text.size() || text[i] != '"') return false;
    ++i;
    out->clear();
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      *out += text[i++];
    }
    if (i >= text.size()) return false;
    ++i;
    return true;
  };
  const auto fail = [&](const std::string& what) {
    *error = path + ": " + what + " at byte " + std::to_string(i);
    return false;
  };
  fields->clear();
  skip();
  if (i >= text.size() || text[i++] != '{') return fail("not a JSON object");
  while (true) {
    skip();
    if (i < text.size() && text[i] == '}') break;
    std::string key, value;
    if (!string_at(&key)) return fail("expected a key");
    skip();
    if (i >= text.size() || text[i++] != ':') return fail("expected ':'");
    skip();
    if (i < text.size() && text[i] == '"') {
      if (!string_at(&value)) return fail("unterminated string");
    } else {
      while (i < text.size() && text[i] != ',' && text[i] != '}' && !std::isspace(static_cast<unsigned char>(text[i]))) {
        value += text[i++];
      }
      if (value.empty()) return fail("expected a value");
    }
    (*fields)[key] = value;
    skip();
    if (i < text.size() && text[i] == ',') {
      ++i;
      continue;
    }
    if (i < text.size() && text[i] == '}') break;
    return fail("expected ',' or '}'");
  }
  return true;
}

void LoadRun(RunRecord* run) {
  run->ok = ReadFlatJson(run->dir + "/summary.json", &run->summary, &run->error);
}

std::vector<RunRecord> FindHumanRuns(const std::string& dir, std::string* error) {
  std::vector<RunRecord> runs;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    *error = dir + " is not a directory";
    return runs;
  }
  std::vector<std::string> dirs;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); !ec && it != std::filesystem::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->path().filename() == "summary.json") dirs.push_back(it->path().parent_path().string());
  }
  std::sort(dirs.begin(), dirs.end());
  std::map<std::string, int> per_world;
  for (const std::string& d : dirs) {
    RunRecord r;
    r.dir = d;
    LoadRun(&r);
    if (!r.ok || r.summary["strategy"] != "human") continue;
    r.world = r.summary["world"];
    r.strategy = "human";
    const std::string end = r.summary["end_reason"];
    if (end == "ERROR" || end == "INTERRUPTED") {   // listed, not counted
      r.ok = false;
      r.error = "end_reason " + end;
    }
    r.repeat = ++per_world[r.world];
    runs.push_back(std::move(r));
  }
  return runs;
}

int EpisodeComputeThreads(unsigned cores, int jobs) {
  return std::clamp(static_cast<int>(cores) / std::max(1, jobs), 1, 2);
}

namespace {

std::map<std::string, std::string>& Labels() {
  static std::map<std::string, std::string> labels = {{"human", "Human"}};
  return labels;
}

}  // namespace

void SetStrategyLabels(std::map<std::string, std::string> labels) {
  labels.emplace("human", "Human");
  Labels() = std::move(labels);
}

std::string StrategyLabel(const std::string& strategy) {
  // A grid's series: the strategy's label and its parameters.
  if (const size_t at = strategy.find('@'); at != std::string::npos) {
    return StrategyLabel(strategy.substr(0, at)) + " " + strategy.substr(at + 1);
  }
  const auto found = Labels().find(strategy);
  return found == Labels().end() ? strategy : found->second;
}

bool WriteResultsCsv(const std::vector<RunRecord>& runs, const std::string& path, std::string* error) {
  std::ofstream out(path);
  const char* const keys[] = {"ori", "ori_achievable", "precision", "oni", "objects_detected", "objects_total", "sim_time_s",
                              "wall_time_s", "views_reached", "views_failed", "path_length_m", "end_reason"};
  out << "world,strategy,params,repeat";
  for (const char* k : keys) out << ',' << k;
  out << ",speed,dir\n";
  for (const RunRecord& r : runs) {
    // A grid's series "strategy@params" is split into its two columns.
    const size_t at = r.strategy.find('@');
    out << CsvField(r.world) << ',' << CsvField(r.strategy.substr(0, at)) << ','
        << CsvField(at == std::string::npos ? "" : r.strategy.substr(at + 1)) << ',' << r.repeat;
    for (const char* k : keys) {
      const auto it = r.summary.find(k);
      out << ',' << (it == r.summary.end() || it->second == "null" ? "" : CsvField(it->second));
    }
    const double sim = r.Number("sim_time_s"), wall = r.Number("wall_time_s");
    out << ',' << (sim > 0 && wall > 0 ? Fixed(sim / wall, 1) : "") << ',' << CsvField(r.ok ? r.dir : r.dir + " (" + r.error + ")")
        << '\n';
  }
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

bool WriteSummaryMarkdown(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                          const std::vector<std::string>& strategies, const std::string& path, std::string* error) {
  std::ofstream out(path);
  out << "# Benchmark summary\n\n"
         "Final values per episode, averaged over the repeats (min–max in brackets when they differ). "
         "ORI achievable measures against the voxels some reachable camera pose can see, precision is the share "
         "of the map's occupied voxels within a voxel of a true surface (docs/metrics.md); "
         "speed is sim time over wall time.\n";
  for (const std::string& world : worlds) {
    out << "\n## " << world << "\n\n"
        << "| strategy | runs | final ORI | ORI achievable | precision | ONI | sim time [s] | views reached | wall time [s] | speed |\n"
        << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string& strategy : strategies) {
      const auto selected = Select(runs, world, strategy);
      if (selected.empty()) continue;
      out << "| " << StrategyLabel(strategy) << " | " << selected.size() << " | " << Cell(Of(selected, "ori"), 3) << " | "
          << Cell(Of(selected, "ori_achievable"), 3) << " | " << Cell(Of(selected, "precision"), 4) << " | "
          << Cell(Of(selected, "oni"), 2) << " | "
          << Cell(Of(selected, "sim_time_s"), 0) << " | " << Cell(Of(selected, "views_reached"), 1) << " | "
          << Cell(Of(selected, "wall_time_s"), 1) << " | ";
      double slowest = 0.0;
      for (const RunRecord* r : selected) {
        const double sim = r->Number("sim_time_s"), wall = r->Number("wall_time_s");
        if (sim > 0 && wall > 0) slowest = slowest == 0.0 ? sim / wall : std::min(slowest, sim / wall);
      }
      out << (slowest > 0 ? Fixed(slowest, 1) + "x" : "–") << " |\n";
    }
    // The top views drawn of its episodes (client/episode_map.h).
    std::string maps;
    for (const std::string& strategy : strategies) {
      for (const RunRecord* r : Select(runs, world, strategy)) {
        const std::filesystem::path png = std::filesystem::path(r->dir) / "map.png";
        if (!std::filesystem::exists(png)) continue;
        std::error_code ec;
        std::filesystem::path link = std::filesystem::relative(png, std::filesystem::path(path).parent_path(), ec);
        if (ec || link.empty()) link = png;
        maps += (maps.empty() ? "" : ", ") + std::string("[") + StrategyLabel(strategy) + " r" + std::to_string(r->repeat) +
                "](" + link.string() + ")";
      }
    }
    if (!maps.empty()) out << "\nMaps (map.png: the final map from above, objects coloured by reconstruction): " << maps << "\n";
  }
  out << "\n## Final ORI\n\n| world |";
  for (const std::string& s : strategies) out << ' ' << StrategyLabel(s) << " |";
  out << " best |\n|---|";
  for (size_t i = 0; i <= strategies.size(); ++i) out << "---|";
  out << '\n';
  for (const std::string& world : worlds) {
    out << "| " << world << " |";
    std::string best;
    double best_ori = -1.0;
    for (const std::string& s : strategies) {
      const Stats st = Of(Select(runs, world, s), "ori");
      out << ' ' << (st.n ? Fixed(st.mean, 3) : "–") << " |";
      if (st.n && st.mean > best_ori) best_ori = st.mean, best = s;
    }
    out << ' ' << (best.empty() ? "–" : StrategyLabel(best)) << " |\n";
  }
  out << "\nEpisodes left out (no readable summary, failed or interrupted):";
  bool any = false;
  for (const RunRecord& r : runs) {
    if (r.ok) continue;
    out << "\n- " << r.world << " " << r.strategy << " r" << r.repeat << ": " << r.error;
    any = true;
  }
  out << (any ? "\n" : " none.\n");
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

std::vector<PlotScript> PlotScripts(const std::vector<RunRecord>& runs, const std::vector<std::string>& worlds,
                                    const std::vector<std::string>& strategies, const std::string& base_dir,
                                    std::string* final_ori_data) {
  const auto relative = [&](const std::string& dir) {
    std::error_code ec;
    const auto rel = std::filesystem::relative(dir, base_dir, ec);
    return (ec || rel.empty() ? std::filesystem::path(dir) : rel).string() + "/timeline.csv";
  };
  // The plot command of one world: a curve per episode, the strategy's colour, the
  // strategy named once in the key.
  const auto curves = [&](const std::string& world, bool with_key) {
    std::string plot;
    for (const std::string& strategy : strategies) {
      bool titled = false;
      for (const RunRecord* r : Select(runs, world, strategy)) {
        if (!plot.empty()) plot += ", \\\n     ";
        plot += Quote(relative(r->dir)) + " skip 1 using 1:3 with steps lw 2 lc rgb '" + Colour(strategies, strategy) + "' ";
        plot += with_key && !titled ? "title " + Quote(StrategyLabel(strategy)) : std::string("notitle");
        titled = true;
      }
    }
    return plot;
  };
  // The world's bound (summary.json's ori_bound, the ORI of every visible voxel), as a
  // dashed line, when its episodes had the oracle.
  const auto bound = [&](const std::string& world, bool with_key) {
    double b = -1.0;
    for (const RunRecord& r : runs) {
      if (r.ok && r.world == world) b = std::max(b, r.Number("ori_bound"));
    }
    if (b <= 0) return std::string();
    return ", \\\n     " + Fixed(b, 4) + " with lines dt 2 lw 1.5 lc rgb '#000000' " +
           (with_key ? "title " + Quote("bound " + Fixed(b, 3) + ": every visible voxel") : std::string("notitle"));
  };
  const std::string style =
      "set datafile separator ','\nset xlabel 'sim time [s]'\nset ylabel 'ORI'\nset yrange [0:1]\nset grid\n"
      "set key bottom right\n";
  std::vector<PlotScript> scripts;
  for (const std::string& world : worlds) {
    const std::string plot = curves(world, true);
    if (plot.empty()) continue;
    PlotScript p;
    p.name = "ori_" + world;
    p.output = "ori_" + world + ".png";
    p.text = "set terminal pngcairo noenhanced size 900,600 font ',11'\nset output " + Quote(p.output) + "\n" + style + "set title " +
             Quote(world + ": object reconstruction index over time") + "\nplot " + plot + bound(world, true) + "\n";
    scripts.push_back(std::move(p));
  }
  // The overview: the worlds in a grid, then the final ORI as clustered bars.
  std::ostringstream data;
  data << "# world";
  for (const std::string& s : strategies) data << ' ' << StrategyLabel(s);
  data << '\n';
  for (const std::string& world : worlds) {
    data << world;
    for (const std::string& s : strategies) {
      const Stats st = Of(Select(runs, world, s), "ori");
      data << ' ' << (st.n ? Fixed(st.mean, 4) : "NaN");
    }
    data << '\n';
  }
  *final_ori_data = data.str();
  const size_t panels = scripts.size() + 1;
  const size_t columns = panels <= 2 ? panels : 3;
  const size_t rows = (panels + columns - 1) / columns;
  PlotScript overview;
  overview.name = "overview";
  overview.output = "overview.png";
  std::ostringstream o;
  o << "set terminal pngcairo noenhanced size " << 520 * columns << ',' << 400 * rows << " font ',10'\nset output 'overview.png'\n"
    << "set multiplot layout " << rows << ',' << columns << " title 'ORI over sim time per world; final ORI per strategy'\n"
    << style;
  for (const std::string& world : worlds) {
    const std::string plot = curves(world, true);
    if (plot.empty()) continue;
    o << "set title " << Quote(world) << "\nplot " << plot << bound(world, false) << "\n";
  }
  o << "set title 'final ORI'\nunset xlabel\nset datafile separator whitespace\nset style data histograms\n"
    << "set style histogram clustered gap 1\nset style fill solid 0.8 border -1\nset xtics rotate by -30\n"
    << "set key top right\nset xrange [-0.5:" << worlds.size() - 0.5 << "]\nplot ";
  for (size_t i = 0; i < strategies.size(); ++i) {
    if (i) o << ", ";
    o << "'plots/final_ori.dat' using " << i + 2 << (i == 0 ? ":xtic(1)" : "") << " lc rgb '" << Colour(strategies, strategies[i])
      << "' title " << Quote(StrategyLabel(strategies[i]));
  }
  o << "\nunset multiplot\n";
  overview.text = o.str();
  scripts.push_back(std::move(overview));
  return scripts;
}

}  // namespace save::client
