// save-sim: the simulation server. Serves save.v1.Simulator, health and reflection.
#include <iostream>

#include "common/memory.h"
#include "common/flags.h"
#include "common/log.h"
#include "common/rpc/service_host.h"
#include "sim_server/service/simulator_service.h"

namespace {

constexpr const char* kDefaultListen = "127.0.0.1:50052";

}  // namespace

int main(int argc, char** argv) {
  save::ReuseLargeAllocations();
  save::rpc::BlockShutdownSignals();
  save::rpc::ServerOptions options;
  options.listen = kDefaultListen;
  save::sim::SimulatorSettings settings;
  settings.worlds_dir = SAVE_DEFAULT_WORLDS_DIR;
  std::string config_path, listen, worlds_dir, log_level = "info";

  save::FlagParser flags("save-sim",
                         "The S-AvE simulation server: indoor worlds, a labelled RGB-D camera, a laser, a\n"
                         "differential-drive robot and ground truth (gRPC service save.v1.Simulator, plus\n"
                         "grpc.health.v1.Health and reflection).");
  flags.AddString("listen", &listen, "HOST:PORT", std::string("address to serve on; port 0 picks a free one (default: ") + kDefaultListen + ")");
  flags.AddString("config", &config_path, "FILE.yaml", "configuration file (see docs/configuration.md); flags override it");
  flags.AddString("worlds", &worlds_dir, "DIR", std::string("directory of world files (default: ") + SAVE_DEFAULT_WORLDS_DIR + ")");
  flags.AddString("port-file", &options.port_file, "FILE", "write the bound port to FILE once serving");
  flags.AddString("log-level", &log_level, "LEVEL", "debug, info, warning or error");
  int64_t compute_threads = -1;
  flags.AddInt("compute-threads", &compute_threads, "N",
               "threads one call computes on, [0, 64]; 0 = the cores, at most 2 (default: the config's, else 0)");
  flags.SetEpilog(
      "Health: service \"\" is liveness, \"save.v1.Simulator\" readiness. SIGINT/SIGTERM shut down\n"
      "gracefully: health turns NOT_SERVING and in-flight calls get shutdown_grace_s to finish.\n"
      "Exit codes: 0 after a clean shutdown, 1 on a startup error, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv); code >= 0) return code;

  try {
    if (!config_path.empty()) {
      const save::YamlFile file = save::LoadYamlFile(config_path);
      save::CheckKeys(file, file.root, {"server", "simulator", "log_level"}, "top level");
      if (const YAML::Node sim = file.root["simulator"]) {
        save::CheckKeys(file, sim, {"worlds_dir"}, "simulator");
        settings.worlds_dir = save::ReadString(file, sim, "worlds_dir", settings.worlds_dir);
      }
      save::rpc::ReadServerOptions(file, &options);
      if (!flags.WasSet("log-level")) log_level = save::ReadString(file, file.root, "log_level", log_level);
    }
  } catch (const save::YamlError& e) {
    std::cerr << "save-sim: " << e.what() << "\n";
    return 1;
  }
  if (!listen.empty()) options.listen = listen;
  if (flags.WasSet("compute-threads")) {
    if (compute_threads < 0 || compute_threads > 64) {
      std::cerr << "save-sim: --compute-threads must be in [0, 64]\n";
      return 2;
    }
    options.compute_threads = static_cast<int>(compute_threads);
  }
  if (!worlds_dir.empty()) settings.worlds_dir = worlds_dir;
  save::LogLevel level;
  if (!save::ParseLogLevel(log_level, &level)) {
    std::cerr << "save-sim: unknown log level '" << log_level << "'\n";
    return 2;
  }
  save::SetLogLevel(level);

  save::sim::SimulatorService service(settings);
  save::rpc::ServiceHost host(options, "save-sim");
  host.AddService(&service, "save.v1.Simulator");
  std::string error;
  if (!host.Start(&error)) {
    std::cerr << "save-sim: " << error << "\n";
    return 1;
  }
  save::rpc::ExitProcess(host.ServeUntilSignal());
}
