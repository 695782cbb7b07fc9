#include "server/service/planner_config.h"

namespace save::planner {
namespace {

/* An integer key in [lo, hi], or YamlError naming it. */
int64_t ReadBounded(const YamlFile& file, const YAML::Node& node, const char* key, int64_t fallback, int64_t lo,
                    int64_t hi) {
  const int64_t v = ReadInt(file, node, key, fallback);
  if (v < lo || v > hi) {
    throw YamlError(Where(file, node[key]) + ": '" + key + "': must be in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

void ReadPlannerConfig(const YamlFile& file, PlannerConfig* config) {
  const YAML::Node planner = file.root["planner"];
  if (!planner) return;
  RequireMap(file, planner, "planner");
  CheckKeys(file, planner,
            {"max_sessions", "max_scan_points", "ontology", "max_session_memory_mib", "max_memory_mib",
             "max_buffered_scan_mib", "data_dir", "fsync", "snapshot_every"},
            "planner");
  PlannerLimits& l = config->limits;
  config->ontology = ReadString(file, planner, "ontology", config->ontology);
  l.max_sessions = static_cast<int>(ReadBounded(file, planner, "max_sessions", l.max_sessions, 1, 10000));
  l.max_scan_points = static_cast<size_t>(
      ReadBounded(file, planner, "max_scan_points", static_cast<int64_t>(l.max_scan_points), 1, 50'000'000));
  l.max_session_memory_bytes =
      static_cast<size_t>(ReadBounded(file, planner, "max_session_memory_mib",
                                      static_cast<int64_t>(l.max_session_memory_bytes >> 20), 1, 1 << 20))
      << 20;
  l.max_memory_bytes = static_cast<size_t>(ReadBounded(file, planner, "max_memory_mib",
                                                       static_cast<int64_t>(l.max_memory_bytes >> 20), 1, 1 << 22))
                       << 20;
  l.max_buffered_scan_bytes =
      static_cast<size_t>(ReadBounded(file, planner, "max_buffered_scan_mib",
                                      static_cast<int64_t>(l.max_buffered_scan_bytes >> 20), 1, 1 << 20))
      << 20;
  config->data_dir.path = ReadString(file, planner, "data_dir", config->data_dir.path);
  config->data_dir.sync = ReadBool(file, planner, "fsync", config->data_dir.sync);
  config->data_dir.snapshot_every = static_cast<uint32_t>(
      ReadBounded(file, planner, "snapshot_every", config->data_dir.snapshot_every, 1, 1'000'000));
}

}  // namespace save::planner
