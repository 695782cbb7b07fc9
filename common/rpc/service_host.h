// ServiceHost runs the gRPC server of one of the project's binaries the same way for
// both: the services it is given (callback API), the standard health service, reflection
// (v1alpha, the only one Debian's gRPC 1.51 ships; off when tokens are required), TLS and
// bearer tokens when configured, raised message limits, the CallPool that does the calls'
// work, the Watchdog that ends idle streams, one log line per request, and a graceful
// shutdown with a hard limit.
//
// States: constructed -> Start() -> serving -> Shutdown() -> Wait() returns. Health:
// liveness "" is SERVING from Start(); each service's readiness name (its full proto
// name, e.g. "save.v1.Planner") is SERVING from Start() on, NOT_SERVING while the call
// pool's queue is full (the server cannot take calls), and for good once Shutdown() has
// begun, before it drains in-flight calls for at most shutdown_grace_s.
//
// Start/Shutdown are meant for one controlling thread (main, or a test).
//
//   BlockShutdownSignals();                 // first thing in main(), before any thread
//   ServiceHost host(options, "save-planner");
//   PlannerService service(..., host.context());
//   host.AddService(&service, "save.v1.Planner");
//   if (!host.Start(&error)) ...
//   return host.ServeUntilSignal();
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "common/rpc/call_context.h"
#include "common/yaml_file.h"

namespace save::rpc {

/* Options every server shares; the `server:` section of its --config file. */
struct ServerOptions {
  std::string listen;                    // host:port; port 0 = any free port
  int workers = 4;                       // threads that do the calls' work
  int max_queued_calls = 256;            // calls that may wait for a worker; beyond: RESOURCE_EXHAUSTED
  double stream_idle_timeout_s = 30.0;   // a stream read or write may wait this long for its client
  int max_message_bytes = 64 << 20;      // receive and send limit per message
  double shutdown_grace_s = 5.0;         // how long in-flight calls may finish at shutdown
  int compute_threads = 0;               // threads one call computes on; 0 = cores, at most 2
  std::string port_file;                 // if set, the bound port is written there once serving
  // A second, plaintext port that serves only the health service (the same answers as
  // on `listen`), for probes that cannot do TLS; empty = none.
  std::string health_listen;
  // Security (docs/security.md). TLS with a certificate and its key; with a client CA,
  // clients must present a certificate it signed (mutual TLS).
  std::string tls_cert_file, tls_key_file, tls_client_ca_file;
  std::string tokens_file;               // bearer tokens; empty = no authentication
  bool allow_insecure = false;           // serve a non-loopback address without TLS and tokens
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
  /* Reads the TLS files and the token file named in `options`; a file that cannot be read
     is reported by Start(). */
  ServiceHost(ServerOptions options, std::string program);
  ~ServiceHost();
  ServiceHost(const ServiceHost&) = delete;
  ServiceHost& operator=(const ServiceHost&) = delete;

  const CallContext& context() const { return context_; }
  /* Registers a service (not owned; it must outlive the host). Call before Start(). */
  void AddService(grpc::Service* service, std::string readiness_name);
  /* Checks the security settings, builds, binds and starts serving. false with `error`
     set when a file cannot be read, the address is not loopback and security is off
     (unless allow_insecure), or the address cannot be bound. */
  bool Start(std::string* error);
  int port() const { return port_; }
  int health_port() const { return health_port_; }   // 0 without health_listen
  /* Health to NOT_SERVING, refuse new calls, wait for in-flight ones up to the grace
     period, then cancel them. Idempotent. */
  void Shutdown();
  /* Waits for SIGINT or SIGTERM (blocked with BlockShutdownSignals), shuts down, returns 0.
     The whole shutdown takes at most shutdown_grace_s plus one second: past that, the
     process exits at once, whatever is still running. */
  int ServeUntilSignal();

 private:
  void WatchLoad();
  void SetHealth(const std::string& name, bool serving);   // on both servers

  ServerOptions options_;
  std::string program_;
  std::unique_ptr<CallPool> pool_;
  std::unique_ptr<Watchdog> watchdog_;
  TokenTable tokens_;
  std::string setup_error_;   // a TLS or token file that could not be read
  CallContext context_;
  std::vector<std::pair<grpc::Service*, std::string>> services_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<grpc::Server> health_server_;   // health_listen's, or null
  int port_ = 0;
  int health_port_ = 0;
  bool shut_down_ = false;
  std::atomic<bool> ready_{false};          // readiness as last set by WatchLoad
  std::atomic<bool> shutting_down_{false};  // WatchLoad no longer touches readiness
  std::atomic<Watchdog::Id> load_timer_{0};
  // Calls other than health checks that have started and not finished; counted by the
  // request-log interceptor. Heap-allocated so interceptors never outlive it.
  std::unique_ptr<std::atomic<int>> in_flight_ = std::make_unique<std::atomic<int>>(0);
};

}  // namespace save::rpc
