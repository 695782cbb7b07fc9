// RunServerMain: the start-up both servers share, so each main() says only what is its
// own. It sets the allocator and the signal mask before any thread exists, parses the
// flags every server takes (address, config file, port file, log level, compute threads,
// TLS, tokens) plus the program's own, reads the config file's `server:` section and
// log level (flags win), builds the program's service, serves until SIGINT or SIGTERM
// and shuts down gracefully.
//
// Exit codes: 0 after a clean shutdown, 1 on a start-up error (a bad config, a file that
// cannot be read, an address that cannot be served), 2 on a usage error.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <grpcpp/impl/service_type.h>

#include "common/flags.h"
#include "common/rpc/service_host.h"
#include "common/yaml_file.h"

namespace save::rpc {

struct ServerProgram {
  std::string name;              // "save-planner"
  std::string summary;           // the first lines of --help
  std::string default_listen;    // "127.0.0.1:50051"
  std::string readiness;         // the health name of its service, "save.v1.Planner"
  std::string help_extra;        // appended to the shared part of the --help epilog
  std::vector<std::string> config_sections;   // top-level keys it reads besides server, log_level
  /* Adds the program's own flags (their variables must outlive RunServerMain). */
  std::function<void(FlagParser& flags)> add_flags;
  /* Runs right after the flags are parsed: true when a flag asked only for something to
     be printed (e.g. --list-strategies), which it printed; the program then exits 0
     without serving. */
  std::function<bool()> print_only;
  /* Reads the program's sections of a config file; throws YamlError. */
  std::function<void(const YamlFile& file)> read_config;
  /* Applies the program's flags over its config and builds its service; false with
     `error` when it cannot (exit 1). Runs after the config is read, before serving. */
  std::function<bool(const FlagParser& flags, const CallContext& context, std::unique_ptr<grpc::Service>* service,
                     std::string* error)>
      make_service;
};

int RunServerMain(const ServerProgram& program, int argc, char** argv);

}  // namespace save::rpc
