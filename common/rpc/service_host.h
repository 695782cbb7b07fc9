// ServiceHost runs the gRPC server of one of the project's binaries the same way for
// both: the services it is given, the standard health service, reflection (v1alpha, the
// only one Debian's gRPC 1.51 ships), raised message limits, a bounded thread pool, one
// log line per request, and a graceful shutdown.
//
// States: constructed -> Start() -> serving -> Shutdown() -> Wait() returns. Health:
// liveness "" is SERVING from Start(); each service's readiness name (its full proto
// name, e.g. "save.v1.Planner") is SERVING from Start() on; Shutdown() turns both to
// NOT_SERVING before it drains in-flight calls for at most shutdown_grace_s.
//
// Start/Shutdown/Wait are meant for one controlling thread (main, or a test).
//
//   BlockShutdownSignals();                 // first thing in main(), before any thread
//   ServiceHost host(options, "save-planner");
//   host.AddService(&planner_service);
//   if (!host.Start(&error)) ...
//   return host.ServeUntilSignal();
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "common/yaml_file.h"

namespace save::rpc {

/* Options every server shares; the `server:` section of its --config file. */
struct ServerOptions {
  std::string listen;                    // host:port; port 0 = any free port
  int max_threads = 16;                  // concurrent calls served (sync server threads)
  int max_message_bytes = 64 << 20;      // receive and send limit per message
  double shutdown_grace_s = 5.0;         // how long in-flight calls may finish at shutdown
  int compute_threads = 0;               // threads one call computes on; 0 = cores, at most 2
  std::string port_file;                 // if set, the bound port is written there once serving
};

/* Reads the optional `server:` map of a config file into `options`; keys not given keep
   their value. Throws YamlError naming file, line and key. */
void ReadServerOptions(const YamlFile& file, ServerOptions* options);

/* Ends the process with `code` once the server has shut down, without running
   destructors: gRPC 1.51's library shutdown (run by ~grpc::Server) can wait ~10 s for an
   executor thread's poll timeout after a client streamed through it. The server has
   already drained and closed its port by then, so nothing is lost. */
[[noreturn]] void ExitProcess(int code);

/* Blocks SIGINT and SIGTERM in the calling thread so every thread created afterwards
   inherits the mask and ServeUntilSignal() can take them with sigwait. */
void BlockShutdownSignals();

class ServiceHost {
 public:
  ServiceHost(ServerOptions options, std::string program);
  ~ServiceHost();
  ServiceHost(const ServiceHost&) = delete;
  ServiceHost& operator=(const ServiceHost&) = delete;

  /* Registers a service (not owned; it must outlive the host). Call before Start(). */
  void AddService(grpc::Service* service, std::string readiness_name);
  /* Builds, binds and starts serving. false with `error` set when the address cannot be
     bound. */
  bool Start(std::string* error);
  int port() const { return port_; }
  /* Health to NOT_SERVING, refuse new calls, wait for in-flight ones up to the grace
     period, then cancel them. Idempotent. */
  void Shutdown();
  /* Waits for SIGINT or SIGTERM (blocked with BlockShutdownSignals), shuts down, returns 0. */
  int ServeUntilSignal();

 private:
  ServerOptions options_;
  std::string program_;
  std::vector<std::pair<grpc::Service*, std::string>> services_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
  // Calls other than health checks that have started and not finished; counted by the
  // request-log interceptor. Heap-allocated so interceptors never outlive it.
  std::unique_ptr<std::atomic<int>> in_flight_ = std::make_unique<std::atomic<int>>(0);
};

}  // namespace save::rpc
