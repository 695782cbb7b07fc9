// save-planner: the planning server. Serves save.v1.Planner, health and reflection.
#include <iostream>

#include "common/log.h"
#include "common/rpc/server_main.h"
#include "server/service/planner_service.h"
#include "server/store/data_dir.h"

namespace {

using save::ReadInt;
using save::YamlError;
using save::YamlFile;

struct PlannerSettings {
  save::planner::PlannerLimits limits;
  std::string ontology = SAVE_DEFAULT_ONTOLOGY;
  save::planner::DataDir::Options data_dir;
  // Flags, applied over the config.
  std::string ontology_flag, data_dir_flag;
  // Kept for the process's lifetime (the service points at them).
  save::planner::Ontology loaded_ontology;
  std::unique_ptr<save::planner::DataDir> store;
};

/* An integer key in [lo, hi], or YamlError naming it. */
int64_t ReadBounded(const YamlFile& file, const YAML::Node& node, const char* key, int64_t fallback, int64_t lo,
                    int64_t hi) {
  const int64_t v = ReadInt(file, node, key, fallback);
  if (v < lo || v > hi) {
    throw YamlError(save::Where(file, node[key]) + ": '" + key + "': must be in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
  }
  return v;
}

void ReadPlannerSection(const YamlFile& file, PlannerSettings* s) {
  const YAML::Node planner = file.root["planner"];
  if (!planner) return;
  save::CheckKeys(file, planner,
                  {"max_sessions", "max_scan_points", "ontology", "max_session_memory_mib", "max_memory_mib", "data_dir",
                   "fsync", "snapshot_every"},
                  "planner");
  save::planner::PlannerLimits& l = s->limits;
  s->ontology = save::ReadString(file, planner, "ontology", s->ontology);
  l.max_sessions = static_cast<int>(ReadBounded(file, planner, "max_sessions", l.max_sessions, 1, 10000));
  l.max_scan_points = static_cast<size_t>(
      ReadBounded(file, planner, "max_scan_points", static_cast<int64_t>(l.max_scan_points), 1, 50'000'000));
  l.max_session_memory_bytes = static_cast<size_t>(ReadBounded(file, planner, "max_session_memory_mib",
                                                               static_cast<int64_t>(l.max_session_memory_bytes >> 20),
                                                               1, 1 << 20))
                               << 20;
  l.max_memory_bytes = static_cast<size_t>(ReadBounded(file, planner, "max_memory_mib",
                                                       static_cast<int64_t>(l.max_memory_bytes >> 20), 1, 1 << 22))
                       << 20;
  s->data_dir.path = save::ReadString(file, planner, "data_dir", s->data_dir.path);
  s->data_dir.sync = save::ReadBool(file, planner, "fsync", s->data_dir.sync);
  s->data_dir.snapshot_every =
      static_cast<uint32_t>(ReadBounded(file, planner, "snapshot_every", s->data_dir.snapshot_every, 1, 1'000'000));
}

}  // namespace

int main(int argc, char** argv) {
  PlannerSettings settings;
  save::rpc::ServerProgram program;
  program.name = "save-planner";
  program.summary =
      "The S-AvE planning server: per-robot semantic maps and next-best-view decisions\n"
      "(gRPC service save.v1.Planner, plus grpc.health.v1.Health and reflection).";
  program.default_listen = "127.0.0.1:50051";
  program.readiness = "save.v1.Planner";
  program.config_sections = {"planner"};
  program.help_extra =
      "With --data-dir, every acknowledged change is on disk before its answer and the sessions\n"
      "are restored at start, before serving (docs/data-dir.md).\n";
  program.add_flags = [&](save::FlagParser& flags) {
    flags.AddString("ontology", &settings.ontology_flag, "FILE.yaml",
                    std::string("typical object sizes for S-AvE (default: ") + SAVE_DEFAULT_ONTOLOGY + ")");
    flags.AddString("data-dir", &settings.data_dir_flag, "DIR",
                    "keep the sessions in DIR, so they survive a restart or a crash (default: in memory only)");
  };
  program.read_config = [&](const YamlFile& file) { ReadPlannerSection(file, &settings); };
  program.make_service = [&](const save::FlagParser&, const save::rpc::CallContext& calls,
                             std::unique_ptr<grpc::Service>* service, std::string* error) {
    if (!settings.ontology_flag.empty()) settings.ontology = settings.ontology_flag;
    if (!settings.data_dir_flag.empty()) settings.data_dir.path = settings.data_dir_flag;
    try {
      settings.loaded_ontology = save::planner::Ontology::Load(settings.ontology);
    } catch (const YamlError& e) {
      *error = e.what();
      return false;
    }
    std::vector<std::shared_ptr<save::planner::Session>> restored;
    if (!settings.data_dir.path.empty()) {
      settings.store = std::make_unique<save::planner::DataDir>(settings.data_dir);
      if (!settings.store->Open(error)) return false;
      const auto report = settings.store->Restore(&restored);
      SAVE_LOG(kInfo) << "data dir " << settings.data_dir.path << ": restored " << report.sessions << " session(s), "
                      << report.records << " journal record(s) replayed in " << report.seconds << " s"
                      << (report.torn_tails ? ", " + std::to_string(report.torn_tails) + " torn tail(s) dropped" : "")
                      << (report.unreadable ? ", " + std::to_string(report.unreadable) + " unreadable set aside" : "");
    }
    auto planner = std::make_unique<save::planner::PlannerService>(settings.limits, &settings.loaded_ontology, calls,
                                                                    settings.store.get());
    planner->Adopt(restored);
    *service = std::move(planner);
    return true;
  };
  return save::rpc::RunServerMain(program, argc, argv);
}
