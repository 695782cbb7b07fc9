// save-bench: side-by-side benchmarks of the project against its library baselines.
#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>

#include "bench/bench_registry.h"
#include "common/flags.h"
#include "common/memory.h"
#include "common/parallel.h"

namespace {

std::string JsonString(const std::string& text) {
  std::ostringstream out;
  out << '"';
  for (const unsigned char c : text) {
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      default:
        if (c < 0x20) out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
        else out << c;
    }
  }
  out << '"';
  return out.str();
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

std::string MachineDescription() {
  std::string cpu = "unknown cpu";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname name{};
  uname(&name);
  return cpu + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores, " + name.sysname + " " + name.release;
}

}  // namespace

int main(int argc, char** argv) {
  save::ReuseLargeAllocations();   // as the servers run: both sides of every case share it
  std::string filter = ".*";
  bool json = false, list = false;
  int64_t repeats = 5, warmup = 2, compute_threads = 0;
  save::FlagParser flags("save-bench",
                         "Runs the project's benchmarks: ours and the library baseline on the same input, in\n"
                         "this process; prints median times, the speed-up and whether the answers agree.\n"
                         "ours_ms and baseline_ms are on one thread each, so speedup is per core; ours_Nt_ms is\n"
                         "ours on the N threads a server computes one call on (--compute-threads), where ours\n"
                         "can use them. Every side runs --warmup times untimed first.");
  flags.AddString("filter", &filter, "REGEX", "run the benchmarks whose name matches (ECMAScript regex, searched)");
  flags.AddBool("json", &json, "print exactly one JSON object instead of a table");
  flags.AddInt("repeats", &repeats, "N", "timed runs per side; medians are reported");
  flags.AddInt("warmup", &warmup, "N", "untimed runs per side before the timed ones, [0, 100]");
  flags.AddInt("compute-threads", &compute_threads, "N",
               "threads of the threaded figure, [0, 64]; 0 = the cores, at most 2, as the servers");
  flags.AddBool("list", &list, "list the benchmarks and exit");
  flags.SetEpilog("Exit codes: 0 when every run benchmark agrees with its baseline, 1 otherwise, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv); code >= 0) return code;
  if (repeats < 1 || repeats > 1000) {
    std::cerr << "save-bench: --repeats must be in [1, 1000]\n";
    return 2;
  }
  if (warmup < 0 || warmup > 100) {
    std::cerr << "save-bench: --warmup must be in [0, 100]\n";
    return 2;
  }
  if (compute_threads < 0 || compute_threads > 64) {
    std::cerr << "save-bench: --compute-threads must be in [0, 64]\n";
    return 2;
  }
  save::SetComputeThreads(static_cast<unsigned>(compute_threads));
  std::regex pattern;
  try {
    pattern = std::regex(filter);
  } catch (const std::regex_error& e) {
    std::cerr << "save-bench: --filter '" << filter << "' is not a valid regex: " << e.what() << "\n";
    return 2;
  }

  std::vector<const save::bench::Benchmark*> selected;
  for (const auto& b : save::bench::Registry()) {
    if (std::regex_search(b.name, pattern)) selected.push_back(&b);
  }
  if (list) {
    for (const auto* b : selected) std::cout << b->name << "  " << b->description << "\n";
    return 0;
  }

  save::bench::BenchOptions options;
  options.repeats = static_cast<int>(repeats);
  options.warmup = static_cast<int>(warmup);
  const std::string threaded_column = "ours_" + std::to_string(save::ComputeThreads()) + "t_ms";
  bool all_agree = true;
  std::ostringstream results;
  if (!json) {
    std::cout << std::left << std::setw(30) << "benchmark" << std::right << std::setw(12) << "ours_ms"
              << std::setw(14) << "baseline_ms" << std::setw(10) << "speedup" << std::setw(13) << threaded_column
              << std::setw(7) << "agree" << "  detail\n";
  }
  for (size_t i = 0; i < selected.size(); ++i) {
    const save::bench::BenchResult r = selected[i]->run(options);
    if (!r.skipped.empty()) {
      // Not run here (its input is missing): neither a result nor a failure.
      if (json) {
        results << (i ? ", " : "") << "{\"name\": " << JsonString(selected[i]->name) << ", \"skipped\": " << JsonString(r.skipped) << "}";
      } else {
        std::cout << std::left << std::setw(30) << selected[i]->name << std::right << std::setw(12) << "-" << std::setw(14) << "-"
                  << std::setw(10) << "-" << std::setw(13) << "-" << std::setw(7) << "skip" << "  " << r.skipped << "\n";
      }
      continue;
    }
    all_agree = all_agree && r.agree;
    const double speedup = r.baseline_ms ? *r.baseline_ms / r.ours_ms : NAN;
    if (json) {
      results << (i ? ", " : "") << "{\"name\": " << JsonString(selected[i]->name)
              << ", \"ours_ms\": " << JsonNumber(r.ours_ms)
              << ", \"baseline_ms\": " << (r.baseline_ms ? JsonNumber(*r.baseline_ms) : "null")
              << ", \"speedup\": " << JsonNumber(speedup)
              << ", \"ours_threaded_ms\": " << (r.ours_threaded_ms ? JsonNumber(*r.ours_threaded_ms) : "null")
              << ", \"threads\": " << r.threads << ", \"agree\": " << (r.agree ? "true" : "false")
              << ", \"detail\": " << JsonString(r.detail) << "}";
    } else {
      std::cout << std::left << std::setw(30) << selected[i]->name << std::right << std::fixed << std::setprecision(3)
                << std::setw(12) << r.ours_ms << std::setw(14)
                << (r.baseline_ms ? JsonNumber(*r.baseline_ms) : std::string("-")) << std::setw(10)
                << (r.baseline_ms ? JsonNumber(speedup) : std::string("-")) << std::setw(13)
                << (r.ours_threaded_ms ? JsonNumber(*r.ours_threaded_ms) : std::string("-")) << std::setw(7)
                << (r.agree ? "yes" : "NO") << "  " << r.detail << "\n";
    }
  }
  if (json) {
    std::cout << "{\"machine\": " << JsonString(MachineDescription()) << ", \"results\": [" << results.str() << "]}\n";
  } else if (selected.empty()) {
    std::cout << "(no benchmark matches '" << filter << "')\n";
  }
  return all_agree ? 0 : 1;
}
