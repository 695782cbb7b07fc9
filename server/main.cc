// save-planner: the planning server. Serves save.v1.Planner, health and reflection.
#include <iostream>

#include "common/log.h"
#include "common/rpc/server_main.h"
#include "server/service/planner_config.h"
#include "server/service/planner_service.h"
#include "server/store/data_dir.h"

namespace {

struct PlannerSettings {
  save::planner::PlannerConfig config;
  // Flags, applied over the config.
  std::string ontology_flag, data_dir_flag;
  // Kept for the process's lifetime (the service points at them).
  save::planner::Ontology ontology;
  std::unique_ptr<save::planner::DataDir> store;
};

}  // namespace

int main(int argc, char** argv) {
  PlannerSettings settings;
  settings.config.ontology = SAVE_DEFAULT_ONTOLOGY;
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
  program.read_config = [&](const save::YamlFile& file) { save::planner::ReadPlannerConfig(file, &settings.config); };
  program.make_service = [&](const save::FlagParser&, const save::rpc::CallContext& calls,
                             std::unique_ptr<grpc::Service>* service, std::string* error) {
    save::planner::PlannerConfig& config = settings.config;
    if (!settings.ontology_flag.empty()) config.ontology = settings.ontology_flag;
    if (!settings.data_dir_flag.empty()) config.data_dir.path = settings.data_dir_flag;
    try {
      settings.ontology = save::planner::Ontology::Load(config.ontology);
    } catch (const save::YamlError& e) {
      *error = e.what();
      return false;
    }
    std::vector<std::shared_ptr<save::planner::Session>> restored;
    if (!config.data_dir.path.empty()) {
      settings.store = std::make_unique<save::planner::DataDir>(config.data_dir);
      if (!settings.store->Open(error)) return false;
      const auto report = settings.store->Restore(&restored);
      SAVE_LOG(kInfo) << "data dir " << config.data_dir.path << ": restored " << report.sessions << " session(s), "
                      << report.records << " journal record(s) replayed in " << report.seconds << " s"
                      << (report.torn_tails ? ", " + std::to_string(report.torn_tails) + " torn tail(s) dropped" : "")
                      << (report.unreadable ? ", " + std::to_string(report.unreadable) + " unreadable set aside" : "");
    }
    auto planner = std::make_unique<save::planner::PlannerService>(config.limits, &settings.ontology, calls,
                                                                    settings.store.get());
    planner->Adopt(restored);
    *service = std::move(planner);
    return true;
  };
  return save::rpc::RunServerMain(program, argc, argv);
}
