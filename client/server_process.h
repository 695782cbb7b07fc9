// ServerProcess starts one of the project's servers (save-planner, save-sim) as a child
// process on a free loopback port and stops it again: the embedded mode of the `save`
// CLI and the integration tests both use it.
//
// The child gets `--listen 127.0.0.1:0 --port-file F` plus the caller's arguments, its
// stdout and stderr go to a log file, and Start() waits until the port file appears.
// Stop() sends SIGTERM and waits for the exit; the destructor does the same.
// Not thread-safe; one owner.
//
//   ServerProcess planner(planner_binary, {"--log-level", "warning"}, log_path);
//   if (!planner.Start(std::chrono::seconds(20), &error)) ...
//   auto channel = MakeChannel(planner.address());
#pragma once

#include <sys/types.h>

#include <csignal>

#include <chrono>
#include <string>
#include <vector>

namespace save::client {

class ServerProcess {
 public:
  ServerProcess(std::string binary, std::vector<std::string> args, std::string log_path);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  /* Spawns the child and waits up to `timeout` for it to report its port. */
  bool Start(std::chrono::milliseconds timeout, std::string* error);
  /* "127.0.0.1:PORT" once started. */
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  /* Sends SIGTERM, waits up to `timeout`, then SIGKILL. Returns the exit status as
     `save` reports it: the exit code, or 128 + signal when it was killed. */
  int Stop(std::chrono::milliseconds timeout = std::chrono::seconds(20));
  /* SIGKILL to its process group at once (a crash, for the tests of what survives one);
     returns 128 + 9. */
  int Kill();
  bool running() const { return pid_ > 0; }
  const std::string& log_path() const { return log_path_; }

 private:
  std::string binary_;
  std::vector<std::string> args_;
  std::string log_path_;
  std::string port_file_;
  pid_t pid_ = -1;
  int port_ = 0;
};

/* Forks and executes argv[0] with `argv`, stdout and stderr written to `log_path`
   (truncated), in `cwd` when not empty, in its own process group, and sent
   `parent_death_signal` when the calling thread's process dies. Its environment is the
   caller's, with GLIBC_TUNABLES set to kMallocTunables (common/memory.h) when the caller
   has none. Returns the pid, or -1 with `error`. */
pid_t SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path, const std::string& cwd,
                   std::string* error, int parent_death_signal = SIGTERM);

/* From now on SIGINT and SIGTERM only set a flag, read by StopRequested (and cleared by
   TakeStopRequest): commands end in order, writing their files, instead of dying. */
void CatchStopSignals();
bool StopRequested();
bool TakeStopRequest();

/* A waitpid status as `save` reports it: the exit code, or 128 + signal. */
int DecodeExitStatus(int status);

/* The directory of the running executable (to find sibling binaries). */
std::string ExecutableDir();

}  // namespace save::client
