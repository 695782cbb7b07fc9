#include "client/server_process.h"

#include "common/memory.h"

#include <sys/prctl.h>

#include <pthread.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>

namespace save::client {
namespace {
std::atomic<bool> g_stop_requested{false};
extern "C" void OnStopSignal(int) { g_stop_requested = true; }
}  // namespace

void CatchStopSignals() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool StopRequested() { return g_stop_requested.load(); }
bool TakeStopRequest() { return g_stop_requested.exchange(false); }

int DecodeExitStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

ServerProcess::ServerProcess(std::string binary, std::vector<std::string> args, std::string log_path)
    : binary_(std::move(binary)), args_(std::move(args)), log_path_(std::move(log_path)) {}

ServerProcess::~ServerProcess() {
  if (running()) Stop();
}

pid_t SpawnProcess(const std::vector<std::string>& argv_strings, const std::string& log_path, const std::string& cwd,
                   std::string* error, int parent_death_signal) {
  std::vector<std::string> copy = argv_strings;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment is built before the fork: only async-signal-safe calls after it.
  std::vector<std::string> environment;
  bool has_tunables = false;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    environment.emplace_back(*e);
    has_tunables = has_tunables || environment.back().rfind("GLIBC_TUNABLES=", 0) == 0;
  }
  if (!has_tunables) environment.push_back(std::string("GLIBC_TUNABLES=") + kMallocTunables);
  std::vector<char*> envp;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    *error = "cannot write " + log_path + ": " + std::strerror(errno);
    return -1;
  }
  // SIGINT and SIGTERM stay blocked from before the fork until the child has its default
  // handlers back: one sent in between is delivered then, not to the parent's handler.
  sigset_t stop_signals, saved;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, &saved);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    // Its own process group: a Ctrl-C on the terminal reaches the owner, which stops the
    // child in order; and the child is told if the owner dies without stopping it (or
    // already has, before the request).
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, parent_death_signal);
    if (::getppid() != parent) ::_exit(127);
    // The parent may have blocked signals for its own sigwait: start from an empty mask.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    const auto die = [](const char* what, const char* path) {
      // Only async-signal-safe calls between fork and exec: the errno as digits.
      char digits[16];
      int n = 0;
      for (int e = errno; n < 15 && (e > 0 || n == 0); e /= 10) digits[n++] = static_cast<char>('0' + e % 10);
      char code[20] = "errno ";
      for (int i = 0; i < n; ++i) code[6 + i] = digits[n - 1 - i];
      code[6 + n] = '\0';
      for (const char* part : {what, path, ": ", static_cast<const char*>(code), "\n"}) {
        if (::write(STDERR_FILENO, part, std::strlen(part)) < 0) break;
      }
      ::_exit(127);
    };
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) die("cannot enter ", cwd.c_str());
    ::execve(argv[0], argv.data(), envp.data());
    die("cannot execute ", argv[0]);
  }
  pthread_sigmask(SIG_SETMASK, &saved, nullptr);
  ::close(log_fd);
  if (pid < 0) *error = std::string("fork failed: ") + std::strerror(errno);
  return pid;
}

bool ServerProcess::Start(std::chrono::milliseconds timeout, std::string* error) {
  port_file_ = log_path_ + ".port";
  ::unlink(port_file_.c_str());
  std::vector<std::string> argv = {binary_, "--listen", "127.0.0.1:0", "--port-file", port_file_};
  argv.insert(argv.end(), args_.begin(), args_.end());
  // A server whose owner died has nobody to drain for: SIGKILL, so it cannot linger.
  pid_ = SpawnProcess(argv, log_path_, "", error, SIGKILL);
  if (pid_ < 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      *error = binary_ + " exited with status " + std::to_string(DecodeExitStatus(status)) + " before serving (see " +
               log_path_ + ")";
      return false;
    }
    std::ifstream in(port_file_);
    if (in >> port_ && port_ > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  *error = binary_ + " did not report a port within " + std::to_string(timeout.count()) + " ms (see " + log_path_ + ")";
  Stop();
  return false;
}

int ServerProcess::Kill() {
  if (pid_ <= 0) return -1;
  ::kill(-pid_, SIGKILL);   // its whole process group: a wrapper's children too (strace's tracee)
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  ::unlink(port_file_.c_str());
  return DecodeExitStatus(status);
}

int ServerProcess::Stop(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
  ::unlink(port_file_.c_str());
  return DecodeExitStatus(status);
}

std::string ExecutableDir() {
  char buffer[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(n));
  return path.substr(0, path.rfind('/'));
}

}  // namespace save::client
