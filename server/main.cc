// save-planner: the planning server. Serves save.v1.Planner, health and reflection.
#include <cstdlib>
#include <iostream>

#include "common/memory.h"
#include "common/flags.h"
#include "common/log.h"
#include "common/rpc/service_host.h"
#include "server/service/planner_service.h"

namespace {

constexpr const char* kDefaultListen = "127.0.0.1:50051";

void ReadPlannerLimits(const save::YamlFile& file, save::planner::PlannerLimits* limits, std::string* ontology) {
  save::CheckKeys(file, file.root, {"server", "planner", "log_level"}, "top level");
  const YAML::Node planner = file.root["planner"];
  if (!planner) return;
  *ontology = save::ReadString(file, planner, "ontology", *ontology);
  save::CheckKeys(file, planner, {"max_sessions", "max_scan_points", "ontology"}, "planner");
  const int64_t sessions = save::ReadInt(file, planner, "max_sessions", limits->max_sessions);
  if (sessions < 1 || sessions > 10000) {
    throw save::YamlError(save::Where(file, planner["max_sessions"]) + ": 'max_sessions': must be in [1, 10000]");
  }
  limits->max_sessions = static_cast<int>(sessions);
  const int64_t points = save::ReadInt(file, planner, "max_scan_points", static_cast<int64_t>(limits->max_scan_points));
  if (points < 1 || points > 50'000'000) {
    throw save::YamlError(save::Where(file, planner["max_scan_points"]) + ": 'max_scan_points': must be in [1, 5e7]");
  }
  limits->max_scan_points = static_cast<size_t>(points);
}

}  // namespace

int main(int argc, char** argv) {
  save::ReuseLargeAllocations();
  save::rpc::BlockShutdownSignals();
  save::rpc::ServerOptions options;
  options.listen = kDefaultListen;
  save::planner::PlannerLimits limits;
  std::string config_path, listen, log_level = "info", ontology_path = SAVE_DEFAULT_ONTOLOGY, ontology_flag;

  save::FlagParser flags("save-planner",
                         "The S-AvE planning server: per-robot semantic maps and next-best-view decisions\n"
                         "(gRPC service save.v1.Planner, plus grpc.health.v1.Health and reflection).");
  flags.AddString("listen", &listen, "HOST:PORT", std::string("address to serve on; port 0 picks a free one (default: ") + kDefaultListen + ")");
  flags.AddString("config", &config_path, "FILE.yaml", "configuration file (see docs/configuration.md); flags override it");
  flags.AddString("ontology", &ontology_flag, "FILE.yaml", std::string("typical object sizes for S-AvE (default: ") + SAVE_DEFAULT_ONTOLOGY + ")");
  flags.AddString("port-file", &options.port_file, "FILE", "write the bound port to FILE once serving");
  flags.AddString("log-level", &log_level, "LEVEL", "debug, info, warning or error");
  int64_t compute_threads = -1;
  flags.AddInt("compute-threads", &compute_threads, "N",
               "threads one call computes on, [0, 64]; 0 = the cores, at most 2 (default: the config's, else 0)");
  flags.SetEpilog(
      "Health: service \"\" is liveness, \"save.v1.Planner\" readiness. SIGINT/SIGTERM shut down\n"
      "gracefully: health turns NOT_SERVING and in-flight calls get shutdown_grace_s to finish.\n"
      "Exit codes: 0 after a clean shutdown, 1 on a startup error, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv); code >= 0) return code;

  try {
    if (!config_path.empty()) {
      const save::YamlFile file = save::LoadYamlFile(config_path);
      ReadPlannerLimits(file, &limits, &ontology_path);
      save::rpc::ReadServerOptions(file, &options);
      if (!flags.WasSet("log-level")) log_level = save::ReadString(file, file.root, "log_level", log_level);
    }
  } catch (const save::YamlError& e) {
    std::cerr << "save-planner: " << e.what() << "\n";
    return 1;
  }
  if (!listen.empty()) options.listen = listen;
  if (flags.WasSet("compute-threads")) {
    if (compute_threads < 0 || compute_threads > 64) {
      std::cerr << "save-planner: --compute-threads must be in [0, 64]\n";
      return 2;
    }
    options.compute_threads = static_cast<int>(compute_threads);
  }
  if (!ontology_flag.empty()) ontology_path = ontology_flag;
  save::planner::Ontology ontology;
  try {
    ontology = save::planner::Ontology::Load(ontology_path);
  } catch (const save::YamlError& e) {
    std::cerr << "save-planner: " << e.what() << "\n";
    return 1;
  }
  save::LogLevel level;
  if (!save::ParseLogLevel(log_level, &level)) {
    std::cerr << "save-planner: unknown log level '" << log_level << "'\n";
    return 2;
  }
  save::SetLogLevel(level);

  save::planner::PlannerService service(limits, &ontology);
  save::rpc::ServiceHost host(options, "save-planner");
  host.AddService(&service, "save.v1.Planner");
  std::string error;
  if (!host.Start(&error)) {
    std::cerr << "save-planner: " << error << "\n";
    return 1;
  }
  save::rpc::ExitProcess(host.ServeUntilSignal());
}
