#include "server/service/planner_main.h"

#include <iostream>

#include "common/log.h"
#include "common/rpc/server_main.h"
#include "server/nbv/info_gain.h"
#include "server/nbv/strategy.h"
#include "server/service/planner_config.h"
#include "server/service/planner_service.h"
#include "server/store/data_dir.h"

namespace save::planner {
namespace {

struct PlannerSettings {
  PlannerConfig config;
  // Flags, applied over the config.
  std::string ontology_flag, data_dir_flag;
  // Kept for the process's lifetime (the service points at them).
  Ontology ontology;
  std::unique_ptr<DataDir> store;
};

}  // namespace

int RunPlanner(int argc, char** argv) {
  PlannerSettings settings;
  settings.config.ontology = SAVE_DEFAULT_ONTOLOGY;
  rpc::ServerProgram program;
  program.name = "save-planner";
  program.summary =
      "The S-AvE planning server: per-robot semantic maps and next-best-view decisions\n"
      "(gRPC service save.v1.Planner, plus grpc.health.v1.Health and reflection).";
  program.default_listen = "127.0.0.1:50051";
  program.readiness = "save.v1.Planner";
  program.config_sections = {"planner"};
  program.help_extra =
      "With --data-dir, every acknowledged change is on disk before its answer and the sessions\n"
      "are restored at start, before serving (docs/data-dir.md).\n"
      "Strategies: " + StrategyRegistry::Global().Names() + "; gain metrics: " + GainMetrics().Names() +
      "\n(--list-strategies shows them with the tunables they read).\n";
  bool list_strategies = false;
  program.add_flags = [&](FlagParser& flags) {
    flags.AddBool("list-strategies", &list_strategies,
                  "print the strategies, gain metrics and NextBestView tunables this planner knows, and exit");
    flags.AddString("ontology", &settings.ontology_flag, "FILE.yaml",
                    std::string("typical object sizes for S-AvE (default: ") + SAVE_DEFAULT_ONTOLOGY + ")");
    flags.AddString("data-dir", &settings.data_dir_flag, "DIR",
                    "keep the sessions in DIR, so they survive a restart or a crash (default: in memory only)");
  };
  program.print_only = [&] {
    if (list_strategies) std::cout << FormatListing(ListPlanner());
    return list_strategies;
  };
  program.read_config = [&](const YamlFile& file) { ReadPlannerConfig(file, &settings.config); };
  program.make_service = [&](const FlagParser&, const rpc::CallContext& calls,
                             std::unique_ptr<grpc::Service>* service, std::string* error) {
    PlannerConfig& config = settings.config;
    if (!settings.ontology_flag.empty()) config.ontology = settings.ontology_flag;
    if (!settings.data_dir_flag.empty()) config.data_dir.path = settings.data_dir_flag;
    try {
      settings.ontology = Ontology::Load(config.ontology);
    } catch (const YamlError& e) {
      *error = e.what();
      return false;
    }
    std::vector<std::shared_ptr<Session>> restored;
    if (!config.data_dir.path.empty()) {
      // No session this planner kept can be larger (DataDir::Options::max_map_bytes).
      const size_t session = config.limits.max_session_memory_bytes;
      config.data_dir.max_map_bytes = session > (~size_t{0} >> 1) ? ~size_t{0} : 2 * session;
      settings.store = std::make_unique<DataDir>(config.data_dir);
      if (!settings.store->Open(error)) return false;
      const auto report = settings.store->Restore(&restored);
      SAVE_LOG(kInfo) << "data dir " << config.data_dir.path << ": restored " << report.sessions << " session(s), "
                      << report.records << " journal record(s) replayed in " << report.seconds << " s"
                      << (report.torn_tails ? ", " + std::to_string(report.torn_tails) + " torn tail(s) dropped" : "")
                      << (report.unreadable ? ", " + std::to_string(report.unreadable) + " unreadable set aside" : "");
    }
    auto planner = std::make_unique<PlannerService>(config.limits, &settings.ontology, calls,
                                                                    settings.store.get());
    planner->Adopt(restored);
    *service = std::move(planner);
    return true;
  };
  return rpc::RunServerMain(program, argc, argv);
}

}  // namespace save::planner
