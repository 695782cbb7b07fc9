#include "client/sweep.h"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "client/map_profiles.h"

namespace save::client {
namespace {

struct FlagRange {
  bool integer;
  double lo, hi;
};

// The `save explore` flags a benchmark passes through to its episodes, with their ranges.
const std::map<std::string, FlagRange>& EpisodeFlags() {
  static const std::map<std::string, FlagRange> flags = {
      {"budget-sim-s", {false, 0.0, 1e7}},  {"camera-width", {true, 64, 1920}}, {"depth-noise-m", {false, 0.0, 0.5}},
      {"max-steps", {true, 1, 100000}},     {"views-per-object", {true, 1, 100}},
  };
  return flags;
}

std::vector<std::string> Split(const std::string& s, char separator) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(s);
  while (std::getline(in, item, separator)) out.push_back(item);
  if (!s.empty() && s.back() == separator) out.push_back("");
  return out;
}

std::string Join(const std::vector<std::string>& items, char separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? std::string(1, separator) : "") + items[i];
  return out;
}

// A word for a POSIX shell, quoted.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A YAML double-quoted scalar.
std::string YamlQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool DuplicateIn(const std::vector<std::string>& items, std::string* which) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (std::find(items.begin(), items.begin() + static_cast<long>(i), items[i]) != items.begin() + static_cast<long>(i)) {
      *which = items[i];
      return true;
    }
  }
  return false;
}

}  // namespace

std::string FlagText(double v) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

std::string Episode::RelativeDir() const { return "runs/" + world + "/" + Series() + "/r" + std::to_string(repeat); }

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  for (std::string& item : Split(s, ',')) {
    if (!item.empty()) out.push_back(std::move(item));
  }
  return out;
}

bool CheckEpisodeFlag(const std::string& name, const std::string& value, std::string* error) {
  if (name == "map-profile") {   // the one flag that takes a name
    if (FindMapProfile(value) != nullptr) return true;
    *error = "--map-profile must be one of " + MapProfileNames() + ", got '" + value + "'";
    return false;
  }
  const auto it = EpisodeFlags().find(name);
  if (it == EpisodeFlags().end()) {
    std::string known = "map-profile";
    for (const auto& [n, range] : EpisodeFlags()) known += ", " + n;
    *error = "'" + name + "' is not a flag an episode takes (" + known + ")";
    return false;
  }
  // Integers as `save explore` parses them (decimal digits only), so that nothing passes
  // here that the episode's own flag parser refuses later.
  const FlagRange& r = it->second;
  char* end = nullptr;
  const double v = r.integer ? static_cast<double>(std::strtoll(value.c_str(), &end, 10)) : std::strtod(value.c_str(), &end);
  const bool number = !value.empty() && end != nullptr && *end == '\0' && !std::isspace(static_cast<unsigned char>(value[0]));
  if (!number || !(v >= r.lo && v <= r.hi)) {
    std::ostringstream range;
    range << "[" << r.lo << ", " << r.hi << "]";
    *error = "--" + name + " must be " + (r.integer ? "an integer" : "a number") + " in " + range.str() + ", got '" + value + "'";
    return false;
  }
  return true;
}

bool ParseGrid(const std::string& text, std::vector<std::pair<std::string, std::vector<std::string>>>* grid,
               std::string* error) {
  grid->clear();
  for (const std::string& axis : Split(text, ';')) {
    if (axis.empty()) continue;
    const size_t eq = axis.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "--grid: '" + axis + "' is not NAME=VALUE,VALUE,...";
      return false;
    }
    const std::string name = axis.substr(0, eq);
    std::vector<std::string> values;
    for (const std::string& v : Split(axis.substr(eq + 1), ',')) {
      if (v.empty()) continue;
      if (!CheckEpisodeFlag(name, v, error)) {
        *error = "--grid: " + *error;
        return false;
      }
      values.push_back(v);
    }
    if (values.empty()) {
      *error = "--grid: '" + name + "' has no values";
      return false;
    }
    std::string twice;
    if (DuplicateIn(values, &twice)) {
      *error = "--grid: '" + name + "' lists " + twice + " twice";
      return false;
    }
    for (const auto& [n, v] : *grid) {
      if (n == name) {
        *error = "--grid names '" + name + "' twice";
        return false;
      }
    }
    grid->emplace_back(name, values);
  }
  return true;
}

bool BuildMatrix(const MatrixSettings& settings, Matrix* matrix, std::string* error) {
  if (settings.worlds.empty()) {
    *error = "--worlds names no world";
    return false;
  }
  if (settings.strategies.empty()) {
    *error = "--strategies names no strategy";
    return false;
  }
  std::string twice;
  if (DuplicateIn(settings.worlds, &twice)) {
    *error = "--worlds names '" + twice + "' twice";
    return false;
  }
  if (DuplicateIn(settings.strategies, &twice)) {
    *error = "--strategies names '" + twice + "' twice";
    return false;
  }
  for (const auto& [name, values] : settings.grid) {
    for (const auto& [common, value] : settings.common) {
      if (common == name) {
        *error = "--" + name + " is given both as a flag and in --grid";
        return false;
      }
    }
  }
  // The grid points, first axis slowest.
  std::vector<std::vector<std::pair<std::string, std::string>>> points = {{}};
  for (const auto& [name, values] : settings.grid) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& point : points) {
      for (const std::string& v : values) {
        next.push_back(point);
        next.back().emplace_back(name, v);
      }
    }
    points = std::move(next);
  }
  const double total = static_cast<double>(settings.worlds.size()) * static_cast<double>(settings.strategies.size()) *
                       static_cast<double>(points.size()) * settings.repeats;
  if (settings.repeats < 1 || total > 100000) {
    *error = "the matrix would have " + std::to_string(static_cast<int64_t>(total)) + " episodes; at most 100000";
    return false;
  }
  matrix->settings = settings;
  matrix->episodes.clear();
  matrix->series.clear();
  const auto params_of = [](const std::vector<std::pair<std::string, std::string>>& point) {
    std::vector<std::string> parts;
    for (const auto& [n, v] : point) parts.push_back(n + "=" + v);
    return Join(parts, ',');
  };
  for (const std::string& strategy : settings.strategies) {
    for (const auto& point : points) {
      const std::string params = params_of(point);
      matrix->series.push_back(params.empty() ? strategy : strategy + "@" + params);
    }
  }
  for (const std::string& world : settings.worlds) {
    for (const std::string& strategy : settings.strategies) {
      for (const auto& point : points) {
        for (int k = 1; k <= settings.repeats; ++k) {
          Episode e;
          e.index = static_cast<int>(matrix->episodes.size());
          e.world = world;
          e.strategy = strategy;
          e.params = params_of(point);
          e.repeat = k;
          e.flags = point;
          matrix->episodes.push_back(std::move(e));
        }
      }
    }
  }
  return true;
}

std::vector<std::string> EpisodeArgs(const Matrix& matrix, const Episode& episode, const std::string& base_dir,
                                     int compute_threads) {
  const std::string& cache = matrix.settings.oracle_cache;
  const std::string oracle_cache = !cache.empty() && cache[0] == '/' ? cache : base_dir + "/" + cache;
  std::vector<std::string> args = {"explore",      "--world", episode.world, "--strategy", episode.strategy,
                                   "--out",        base_dir + "/" + episode.RelativeDir(),
                                   "--seed",       std::to_string(episode.repeat),
                                   "--oracle-cache", oracle_cache};
  if (!matrix.settings.worlds_dir.empty()) args.insert(args.end(), {"--worlds", matrix.settings.worlds_dir});
  if (!matrix.settings.model_path.empty()) args.insert(args.end(), {"--model-path", matrix.settings.model_path});
  if (!matrix.settings.stand_in_boxes.empty()) args.insert(args.end(), {"--stand-in-boxes", matrix.settings.stand_in_boxes});
  if (!matrix.settings.class_map.empty()) args.insert(args.end(), {"--class-map", matrix.settings.class_map});
  for (const auto* flags : {&matrix.settings.common, &episode.flags}) {
    for (const auto& [name, value] : *flags) args.insert(args.end(), {"--" + name, value});
  }
  args.insert(args.end(), {"--compute-threads", std::to_string(compute_threads)});
  return args;
}

bool WriteSweepFile(const Matrix& matrix, const std::string& path, std::string* error) {
  const MatrixSettings& s = matrix.settings;
  std::ostringstream out;
  out << "# save benchmark sweep (docs/deploy.md): `save benchmark --task DIR --index I` runs episode I,\n"
      << "# `save benchmark --collect DIR` merges them. Tab-separated; the episodes follow from the settings.\n"
      << "version\t1\n"
      << "worlds\t" << Join(s.worlds, '\t') << "\n"
      << "strategies\t" << Join(s.strategies, '\t') << "\n"
      << "repeats\t" << s.repeats << "\n";
  for (const auto& [name, values] : s.grid) out << "grid\t" << name << "\t" << Join(values, '\t') << "\n";
  for (const auto& [name, value] : s.common) out << "flag\t" << name << "\t" << value << "\n";
  if (!s.worlds_dir.empty()) out << "worlds_dir\t" << s.worlds_dir << "\n";
  if (!s.model_path.empty()) out << "model_path\t" << s.model_path << "\n";
  if (!s.stand_in_boxes.empty()) out << "stand_in_boxes\t" << s.stand_in_boxes << "\n";
  if (!s.class_map.empty()) out << "class_map\t" << s.class_map << "\n";
  out << "oracle_cache\t" << s.oracle_cache << "\n";
  for (const Episode& e : matrix.episodes) {
    out << "episode\t" << e.index << "\t" << e.world << "\t" << e.strategy << "\t" << e.params << "\t" << e.repeat << "\t"
        << e.RelativeDir() << "\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::trunc);
    file << out.str();
    if (!file.flush()) {
      *error = "cannot write " + tmp;
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot rename " + tmp + " to " + path;
    return false;
  }
  return true;
}

bool ReadSweepFile(const std::string& path, Matrix* matrix, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path + " (not a sweep directory? `save benchmark --emit` writes it)";
    return false;
  }
  MatrixSettings s;
  s.repeats = 0;
  std::vector<std::vector<std::string>> episodes;
  std::vector<int> episode_lines;
  std::string line;
  int number = 0;
  bool versioned = false;
  const auto fail = [&](const std::string& what) {
    *error = path + ":" + std::to_string(number) + ": " + what;
    return false;
  };
  // The settings that hold one path each: the key, the member and what the value is.
  const std::map<std::string, std::pair<std::string MatrixSettings::*, std::string>> paths = {
      {"worlds_dir", {&MatrixSettings::worlds_dir, "DIR"}},
      {"model_path", {&MatrixSettings::model_path, "DIR[:DIR]"}},
      {"stand_in_boxes", {&MatrixSettings::stand_in_boxes, "FILE"}},
      {"class_map", {&MatrixSettings::class_map, "FILE"}},
      {"oracle_cache", {&MatrixSettings::oracle_cache, "DIR"}}};
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f = Split(line, '\t');
    const std::string key = f[0];
    f.erase(f.begin());
    if (key == "version") {
      if (f.size() != 1 || f[0] != "1") return fail("unknown sweep file version");
      versioned = true;
    } else if (key == "worlds") {
      s.worlds = f;
    } else if (key == "strategies") {
      s.strategies = f;
    } else if (key == "repeats") {
      if (f.size() != 1) return fail("expected repeats\\tN");
      s.repeats = std::atoi(f[0].c_str());
      if (s.repeats < 1 || s.repeats > 100) return fail("repeats must be in [1, 100]");
    } else if (key == "grid") {
      if (f.size() < 2) return fail("expected grid\\tNAME\\tVALUE...");
      for (size_t i = 1; i < f.size(); ++i) {
        if (!CheckEpisodeFlag(f[0], f[i], error)) return fail(*error);
      }
      s.grid.emplace_back(f[0], std::vector<std::string>(f.begin() + 1, f.end()));
    } else if (key == "flag") {
      if (f.size() != 2) return fail("expected flag\\tNAME\\tVALUE");
      if (!CheckEpisodeFlag(f[0], f[1], error)) return fail(*error);
      s.common.emplace_back(f[0], f[1]);
    } else if (const auto setting = paths.find(key); setting != paths.end()) {
      if (f.size() != 1 || f[0].empty()) return fail("expected " + key + "\\t" + setting->second.second);
      s.*(setting->second.first) = f[0];
    } else if (key == "episode") {
      if (f.size() != 6) return fail("expected episode\\tINDEX\\tWORLD\\tSTRATEGY\\tPARAMS\\tREPEAT\\tDIR");
      episodes.push_back(f);
      episode_lines.push_back(number);
    } else {
      return fail("unknown line '" + key + "'");
    }
  }
  if (!versioned) return fail("no version line: not a sweep file");
  if (!BuildMatrix(s, matrix, error)) return fail(*error);
  // The episode lines must be exactly the matrix the settings span: an edited or
  // truncated file would otherwise run or collect the wrong episodes.
  if (episodes.size() != matrix->episodes.size()) {
    return fail("lists " + std::to_string(episodes.size()) + " episodes, its settings span " +
                std::to_string(matrix->episodes.size()));
  }
  for (size_t i = 0; i < episodes.size(); ++i) {
    const Episode& e = matrix->episodes[i];
    const std::vector<std::string> want = {std::to_string(e.index), e.world, e.strategy, e.params, std::to_string(e.repeat),
                                           e.RelativeDir()};
    if (episodes[i] != want) {
      number = episode_lines[i];
      return fail("episode " + std::to_string(i) + " does not match the settings (expected " + Join(want, ' ') + ")");
    }
  }
  return true;
}

bool CheckSlurmOptions(const SlurmOptions& options, size_t episodes, std::string* error) {
  // #SBATCH lines are split on whitespace, take quotes and '#' specially, and expand '%'
  // in file names: the directory must need none of that.
  if (options.base_dir.find_first_of(" \t\n\r'\"#%\\") != std::string::npos) {
    *error = "a Slurm job array cannot name the directory '" + options.base_dir +
             "' in its #SBATCH lines (spaces, quotes, '#', '%' or '\\'): choose another --out";
    return false;
  }
  const auto plain = [](const std::string& word) {
    return std::all_of(word.begin(), word.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_.:,-", c); });
  };
  if (!plain(options.partition)) {
    *error = "--partition '" + options.partition + "' is not a partition name (letters, digits, _ . : , -)";
    return false;
  }
  if (!plain(options.time_limit)) {
    *error = "--time-limit '" + options.time_limit + "' is not a Slurm time (e.g. 01:00:00 or 2-00:00:00)";
    return false;
  }
  // Slurm's default MaxArraySize is 1001: indices 0..1000.
  if (episodes > 1001) {
    *error = "the matrix has " + std::to_string(episodes) +
             " episodes; Slurm's default job arrays stop at index 1000 (MaxArraySize): split the matrix (fewer worlds, "
             "strategies or repeats per sweep)";
    return false;
  }
  return true;
}

std::string SlurmArrayScript(const Matrix& matrix, const SlurmOptions& options) {
  const size_t n = matrix.episodes.size();
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "# A save benchmark sweep of " << n << " episodes as a Slurm job array: array task I runs\n"
      << "# episode I of " << options.base_dir << "/sweep.tsv. Submit with `sbatch " << options.base_dir
      << "/sweep.sbatch`;\n"
      << "# rerun one task with `sbatch --array=I " << options.base_dir << "/sweep.sbatch`, then\n"
      << "# `save benchmark --collect " << options.base_dir << "` (docs/deploy.md).\n"
      << "#SBATCH --job-name=save-sweep\n"
      << "#SBATCH --array=0-" << (n == 0 ? 0 : n - 1) << (options.max_parallel > 0 ? "%" + std::to_string(options.max_parallel) : "")
      << "\n"
      << "#SBATCH --cpus-per-task=" << options.cpus_per_task << "\n"
      << "#SBATCH --output=" << options.base_dir << "/logs/task-%a.out\n";
  if (options.mem_mib > 0) out << "#SBATCH --mem=" << options.mem_mib << "M\n";
  if (!options.partition.empty()) out << "#SBATCH --partition=" << options.partition << "\n";
  if (!options.time_limit.empty()) out << "#SBATCH --time=" << options.time_limit << "\n";
  out << "exec " << ShellQuote(options.save_binary) << " benchmark --task " << ShellQuote(options.base_dir) << "\n";
  return out.str();
}

std::string KubernetesIndexedJob(const Matrix& matrix, const KubernetesOptions& options) {
  const size_t n = matrix.episodes.size();
  const std::string cpu = std::to_string(options.cpus_per_task), mem = std::to_string(options.mem_mib) + "Mi";
  std::ostringstream out;
  out << "# A save benchmark sweep of " << n << " episodes as a Kubernetes Indexed Job: completion index I\n"
      << "# runs episode I of sweep.tsv on the volume claim '" << options.claim << "' (the benchmark directory,\n"
      << "# mounted at " << options.mount << "). A failed index is retried alone (backoffLimitPerIndex);\n"
      << "# then `save benchmark --collect DIR` on a copy of the volume (docs/deploy.md).\n"
      << "apiVersion: batch/v1\n"
      << "kind: Job\n"
      << "metadata:\n"
      << "  name: " << options.name << "\n"
      << "  labels:\n"
      << "    app.kubernetes.io/name: save\n"
      << "    app.kubernetes.io/component: sweep\n"
      << "spec:\n"
      << "  completionMode: Indexed\n"
      << "  completions: " << n << "\n"
      << "  parallelism: " << options.parallelism << "\n"
      << "  backoffLimitPerIndex: 2\n"
      << "  maxFailedIndexes: " << n << "\n"
      << "  template:\n"
      << "    metadata:\n"
      << "      labels:\n"
      << "        app.kubernetes.io/name: save\n"
      << "        app.kubernetes.io/component: sweep\n"
      << "    spec:\n"
      << "      restartPolicy: Never\n"
      << "      automountServiceAccountToken: false\n"
      << "      securityContext:\n"
      << "        runAsNonRoot: true\n"
      << "        runAsUser: 10001\n"
      << "        runAsGroup: 10001\n"
      << "        fsGroup: 10001\n"
      << "        seccompProfile:\n"
      << "          type: RuntimeDefault\n"
      << "      containers:\n"
      << "        - name: episode\n"
      << "          image: " << YamlQuote(options.image) << "\n"
      << "          args: [\"benchmark\", \"--task\", " << YamlQuote(options.mount) << "]\n"
      << "          resources:\n"
      << "            requests:\n"
      << "              cpu: \"" << cpu << "\"\n"
      << "              memory: " << mem << "\n"
      << "            limits:\n"
      << "              cpu: \"" << cpu << "\"\n"
      << "              memory: " << mem << "\n"
      << "          securityContext:\n"
      << "            allowPrivilegeEscalation: false\n"
      << "            readOnlyRootFilesystem: true\n"
      << "            capabilities:\n"
      << "              drop: [\"ALL\"]\n"
      << "          volumeMounts:\n"
      << "            - name: sweep\n"
      << "              mountPath: " << YamlQuote(options.mount) << "\n"
      << "            - name: tmp\n"
      << "              mountPath: /tmp\n"
      << "      volumes:\n"
      << "        - name: sweep\n"
      << "          persistentVolumeClaim:\n"
      << "            claimName: " << options.claim << "\n"
      << "        - name: tmp\n"
      << "          emptyDir: {}\n";
  return out.str();
}

}  // namespace save::client
