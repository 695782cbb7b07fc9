#include "common/rpc/server_main.h"

#include <iostream>
#include <thread>

#include "common/log.h"
#include "common/memory.h"

namespace save::rpc {

int RunServerMain(const ServerProgram& program, int argc, char** argv) {
  ReuseLargeAllocations();
  OneArenaPerCore(std::thread::hardware_concurrency());
  BlockShutdownSignals();
  ServerOptions options;
  options.listen = program.default_listen;
  std::string config_path, listen, health_listen, log_level = "info", tls_cert, tls_key, tls_client_ca, tokens;
  int64_t compute_threads = -1, workers = -1;
  bool allow_insecure = false;

  FlagParser flags(program.name, program.summary);
  flags.AddString("listen", &listen, "HOST:PORT",
                  "address to serve on; port 0 picks a free one (default: " + program.default_listen + ")");
  flags.AddString("config", &config_path, "FILE.yaml", "configuration file (see docs/configuration.md); flags override it");
  if (program.add_flags) program.add_flags(flags);
  flags.AddString("health-listen", &health_listen, "HOST:PORT",
                  "also serve the health service alone on this plaintext address, for probes without TLS "
                  "(default: the config's, else none)");
  flags.AddString("port-file", &options.port_file, "FILE", "write the bound port to FILE once serving");
  flags.AddString("log-level", &log_level, "LEVEL", "debug, info, warning or error");
  flags.AddInt("compute-threads", &compute_threads, "N",
               "threads one call computes on, [0, 64]; 0 = the cores, at most 2 (default: the config's, else 0)");
  flags.AddInt("workers", &workers, "N", "threads that do the calls' work, [1, 256] (default: the config's, else 4)");
  flags.AddString("tls-cert", &tls_cert, "FILE.pem", "serve TLS with this certificate (chain); needs --tls-key");
  flags.AddString("tls-key", &tls_key, "FILE.pem", "the certificate's private key");
  flags.AddString("tls-client-ca", &tls_client_ca, "FILE.pem",
                  "mutual TLS: accept only clients with a certificate this CA signed");
  flags.AddString("tokens", &tokens, "FILE.yaml",
                  "require a bearer token from this file on every call but health (docs/security.md)");
  flags.AddBool("allow-insecure", &allow_insecure,
                "serve a non-loopback address without TLS and tokens (refused otherwise)");
  flags.SetEpilog("Health: service \"\" is liveness, \"" + program.readiness +
                  "\" readiness (NOT_SERVING while its\n"
                  "call queue is full). SIGINT/SIGTERM shut down gracefully: health turns NOT_SERVING and\n"
                  "in-flight calls get shutdown_grace_s to finish; the process is gone one second after that.\n" +
                  program.help_extra +
                  "Exit codes: 0 after a clean shutdown, 1 on a startup error, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv); code >= 0) return code;
  if (program.print_only && program.print_only()) return 0;

  try {
    const YamlFile file = config_path.empty() ? YamlFile() : LoadYamlFile(config_path);
    // A file of comments only (every key left at its default) is a config too.
    if (!config_path.empty() && !file.root.IsNull()) {
      std::vector<std::string> known = {"server", "log_level"};
      known.insert(known.end(), program.config_sections.begin(), program.config_sections.end());
      CheckKeys(file, file.root, known, "top level");
      if (program.read_config) program.read_config(file);
      ReadServerOptions(file, &options);
      if (!flags.WasSet("log-level")) log_level = ReadString(file, file.root, "log_level", log_level);
    }
  } catch (const YamlError& e) {
    std::cerr << program.name << ": " << e.what() << "\n";
    return 1;
  }
  if (!listen.empty()) options.listen = listen;
  if (flags.WasSet("health-listen")) options.health_listen = health_listen;
  if (flags.WasSet("compute-threads")) {
    if (compute_threads < 0 || compute_threads > 64) return flags.UsageError("--compute-threads must be in [0, 64]");
    options.compute_threads = static_cast<int>(compute_threads);
  }
  if (flags.WasSet("workers")) {
    if (workers < 1 || workers > 256) return flags.UsageError("--workers must be in [1, 256]");
    options.workers = static_cast<int>(workers);
  }
  if (flags.WasSet("tls-cert")) options.tls_cert_file = tls_cert;
  if (flags.WasSet("tls-key")) options.tls_key_file = tls_key;
  if (flags.WasSet("tls-client-ca")) options.tls_client_ca_file = tls_client_ca;
  if (flags.WasSet("tokens")) options.tokens_file = tokens;
  if (flags.WasSet("allow-insecure")) options.allow_insecure = allow_insecure;
  LogLevel level;
  if (!ParseLogLevel(log_level, &level)) return flags.UsageError("unknown log level '" + log_level + "'");
  SetLogLevel(level);

  std::unique_ptr<grpc::Service> service;   // declared first: it must outlive the host
  ServiceHost host(options, program.name);
  std::string error;
  if (!program.make_service(flags, host.context(), &service, &error)) {
    std::cerr << program.name << ": " << error << "\n";
    return 1;
  }
  host.AddService(service.get(), program.readiness);
  if (!host.Start(&error)) {
    std::cerr << program.name << ": " << error << "\n";
    return 1;
  }
  ExitProcess(host.ServeUntilSignal());
}

}  // namespace save::rpc
