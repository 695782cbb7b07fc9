// save load: the planner under the load of a fleet, on loopback. Each of N sessions is one
// robot: it integrates captures and asks NextBestView after NextBestView, reporting each
// goal reached, all sessions at once. Prints the calls that failed (by code), latency
// percentiles per call, the planner's resident memory, and per round the memory left once
// the round's sessions are deleted. A benchmark, not a test: the numbers depend on the
// machine; only the error count has a target (0).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "client/channel.h"
#include "client/commands.h"
#include "client/relay.h"
#include "client/server_process.h"
#include "common/flags.h"

namespace save::client {
namespace {

using Clock = std::chrono::steady_clock;

/* Resident memory of a process, MiB (VmRSS), or -1. */
double RssMiB(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1.0;
}

/* Latencies of one kind of call, and the failures by status code. */
class CallStats {
 public:
  void Add(const std::string& call, double ms, const grpc::Status& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.ok()) {
      ms_[call].push_back(ms);
    } else {
      ++errors_[call + " " + std::to_string(status.error_code())];
      if (first_error_.empty()) first_error_ = call + ": " + status.error_message();
    }
  }
  void Answer(bool done) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(done ? done_ : goals_);
  }
  size_t errors() const {
    size_t n = 0;
    for (const auto& [what, count] : errors_) n += count;
    return n;
  }
  void Print(std::ostream& out) {
    out << std::left << std::setw(16) << "call" << std::right << std::setw(8) << "ok" << std::setw(10) << "p50 ms"
        << std::setw(10) << "p99 ms" << std::setw(10) << "max ms" << "\n";
    for (auto& [call, times] : ms_) {
      std::vector<double>& values = times;   // a lambda may not capture a structured binding before C++20 (clang-15)
      std::sort(values.begin(), values.end());
      const auto at = [&](double q) { return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))]; };
      out << std::left << std::setw(16) << call << std::right << std::setw(8) << values.size() << std::fixed
          << std::setprecision(1) << std::setw(10) << at(0.50) << std::setw(10) << at(0.99) << std::setw(10)
          << values.back() << "\n";
    }
    out << "NextBestView answers: " << goals_ << " goals (reported reached), " << done_ << " done\n";
    out << "errors: " << errors();
    for (const auto& [what, count] : errors_) out << "  [" << what << "] " << count;
    if (!first_error_.empty()) out << "\nfirst error: " << first_error_;
    out << "\n";
  }

 private:
  std::mutex mutex_;   // guards everything below
  std::map<std::string, std::vector<double>> ms_;
  std::map<std::string, size_t> errors_;
  std::string first_error_;
  size_t goals_ = 0, done_ = 0;
};

std::unique_ptr<grpc::ClientContext> Deadline() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  return context;
}

/* Runs `call` (a status) and files its latency or failure under `name`. */
template <typename Call>
grpc::Status Timed(CallStats* stats, const std::string& name, Call call) {
  const auto start = Clock::now();
  const grpc::Status status = call();
  stats->Add(name, std::chrono::duration<double, std::milli>(Clock::now() - start).count(), status);
  return status;
}

struct Capture {
  v1::Pose2D pose;
  std::vector<v1::CaptureResponse> messages;
};

/* One robot: its session through `decisions` decisions, a capture integrated after each. */
void RunRobot(const std::string& address, const ClientSecurity& security, const std::string& session,
              const std::vector<Capture>& captures, int decisions, CallStats* stats) {
  auto planner = v1::Planner::NewStub(MakeChannel(address, security));
  v1::CreateSessionRequest create;
  create.set_session_id(session);
  v1::CreateSessionResponse created;
  if (!Timed(stats, "CreateSession", [&] { return planner->CreateSession(Deadline().get(), create, &created); })
           .ok()) {
    return;
  }
  int scans = 0;
  const auto integrate = [&](size_t i) {
    std::vector<v1::CaptureResponse> messages = captures[i % captures.size()].messages;
    v1::IntegrateScanResponse response;
    const std::string scan_id = "scan-" + std::to_string(++scans);
    Timed(stats, "IntegrateScan", [&] { return IntegrateCapture(*planner, session, &messages, scan_id, &response); });
  };
  for (size_t i = 0; i < captures.size(); ++i) integrate(i);
  for (int d = 0; d < decisions; ++d) {
    v1::NextBestViewRequest request;
    request.set_session_id(session);
    *request.mutable_robot_pose() = captures[d % captures.size()].pose;
    request.set_request_id("decision-" + std::to_string(d));
    // Objects stay targets after a view (up to 100 reached views each), so the decisions
    // compute gains and paths as an exploring robot's do, rather than answer DONE.
    request.mutable_parameters()->set_views_per_object(100);
    v1::NextBestViewResponse decision;
    if (!Timed(stats, "NextBestView", [&] { return planner->NextBestView(Deadline().get(), request, &decision); })
             .ok()) {
      continue;
    }
    stats->Answer(decision.done());
    if (decision.done()) {
      integrate(static_cast<size_t>(d));
      continue;
    }
    v1::ReportOutcomeRequest report;
    report.set_session_id(session);
    report.set_decision_id(decision.decision_id());
    report.set_outcome(v1::OUTCOME_REACHED);
    report.set_travelled_m(1.0);
    v1::ReportOutcomeResponse ack;
    Timed(stats, "ReportOutcome", [&] { return planner->ReportOutcome(Deadline().get(), report, &ack); });
    integrate(static_cast<size_t>(d));
  }
}

}  // namespace

int RunLoad(int argc, const char* const* argv) {
  std::string planner_address, sim_address, world = "prof_office";
  int64_t sessions = 16, decisions = 200, rounds = 1, views = 4, planner_pid = 0;
  FlagParser flags("save load",
                   "Puts a planner under the load of a fleet on loopback: every session is a robot\n"
                   "that integrates captures and asks NextBestView after NextBestView (each goal\n"
                   "reported reached, then a capture integrated; an object stays a target for up to\n"
                   "100 views), all sessions at once. Prints the\n"
                   "failed calls by status code, p50/p99 latency per call, and the planner's resident\n"
                   "memory after each round (its sessions deleted). Without --planner/--sim it starts\n"
                   "both (default configuration) and stops them at the end.");
  flags.AddString("planner", &planner_address, "HOST:PORT", "a running planner (default: start one)");
  flags.AddString("sim", &sim_address, "HOST:PORT", "a running simulator for the captures (default: start one)");
  flags.AddInt("planner-pid", &planner_pid, "PID", "with --planner: its process, to read its memory");
  flags.AddString("world", &world, "NAME", "where the captures are taken (default prof_office)");
  flags.AddInt("sessions", &sessions, "N", "robots at once, [1, 1000] (default 16)");
  flags.AddInt("decisions", &decisions, "N", "NextBestView calls per session per round, [1, 100000] (default 200)");
  flags.AddInt("rounds", &rounds, "N", "rounds of sessions created, loaded and deleted, [1, 1000] (default 1)");
  flags.AddInt("views", &views, "N", "captures taken, turning on the spot, that the sessions cycle through (default 4)");
  ClientSecurity security;
  AddSecurityFlags(&flags, &security);
  flags.SetEpilog(
      "Example: save load --sessions 16 --decisions 200\n"
      "         save load --rounds 10 --decisions 20     (memory: does it level off?)\n"
      "Exit codes: 0 when every call succeeded, 1 when some failed, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (sessions < 1 || sessions > 1000) return flags.UsageError("--sessions must be in [1, 1000]");
  if (decisions < 1 || decisions > 100000) return flags.UsageError("--decisions must be in [1, 100000]");
  if (rounds < 1 || rounds > 1000) return flags.UsageError("--rounds must be in [1, 1000]");
  if (views < 1 || views > 64) return flags.UsageError("--views must be in [1, 64]");
  if (planner_address.empty() != sim_address.empty()) return flags.UsageError("give both --planner and --sim, or neither");
  std::string error;
  if (!security.Load(&error)) return flags.UsageError(error);
  for (const std::string& address : {planner_address, sim_address}) {
    if (!address.empty() && !security.SafeFor(address, &error)) return flags.UsageError(error);
  }

  std::unique_ptr<ServerProcess> planner_process, sim_process;
  if (planner_address.empty()) {
    const std::string logs = "/tmp/save-load-" + std::to_string(::getpid());
    planner_process = std::make_unique<ServerProcess>(ExecutableDir() + "/save-planner", std::vector<std::string>{},
                                                      logs + "-planner.log");
    sim_process = std::make_unique<ServerProcess>(ExecutableDir() + "/save-sim", std::vector<std::string>{},
                                                  logs + "-sim.log");
    if (!planner_process->Start(std::chrono::seconds(30), &error) || !sim_process->Start(std::chrono::seconds(30), &error)) {
      std::cerr << "save load: cannot start the servers: " << error << "\n";
      return 1;
    }
    planner_address = planner_process->address();
    sim_address = sim_process->address();
    planner_pid = planner_process->pid();
  }
  const ClientSecurity none;
  auto sim = v1::Simulator::NewStub(MakeChannel(sim_address, planner_process ? none : security));

  // The captures: turning on the spot at the spawn.
  v1::LoadWorldRequest load;
  load.set_world(world);
  v1::LoadWorldResponse loaded;
  grpc::ClientContext load_context;
  grpc::Status status = sim->LoadWorld(&load_context, load, &loaded);
  if (!status.ok()) {
    std::cerr << "save load: LoadWorld: " << status.error_message() << "\n";
    return 1;
  }
  std::vector<Capture> captures;
  for (int v = 0; v < views; ++v) {
    if (v > 0) {
      v1::ExecutePathRequest turn;
      *turn.add_path() = captures.back().pose;
      turn.mutable_path(0)->set_yaw(captures.back().pose.yaw() + 2 * M_PI / views);
      turn.set_no_captures(true);
      grpc::ClientContext context;
      auto reader = sim->ExecutePath(&context, turn);
      v1::ExecutePathProgress progress;
      while (reader->Read(&progress)) {}
      status = reader->Finish();
    }
    Capture capture;
    if (status.ok()) status = TakeCapture(*sim, &capture.messages);
    if (!status.ok() || capture.messages.empty()) {
      std::cerr << "save load: the captures: " << status.error_message() << "\n";
      return 1;
    }
    capture.pose = capture.messages.front().robot_pose();
    captures.push_back(std::move(capture));
  }

  std::cout << "save load: " << sessions << " sessions x " << decisions << " decisions, " << rounds << " round(s), "
            << views << " captures of " << world << " (" << captures.front().messages.size()
            << " chunks each), planner " << planner_address << "\n";
  std::cout << "planner RSS before: " << std::fixed << std::setprecision(1) << RssMiB(static_cast<pid_t>(planner_pid))
            << " MiB\n";
  CallStats stats;
  const auto start = Clock::now();
  for (int64_t round = 0; round < rounds; ++round) {
    std::atomic<bool> loading{true};
    double peak = 0.0;
    std::thread watch([&] {
      while (loading.load()) {
        peak = std::max(peak, RssMiB(static_cast<pid_t>(planner_pid)));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
    std::vector<std::thread> robots;
    for (int64_t s = 0; s < sessions; ++s) {
      robots.emplace_back(RunRobot, planner_address, planner_process ? none : security,
                          "load-" + std::to_string(round) + "-" + std::to_string(s), std::cref(captures),
                          static_cast<int>(decisions), &stats);
    }
    for (auto& r : robots) r.join();
    auto planner = v1::Planner::NewStub(MakeChannel(planner_address, planner_process ? none : security));
    for (int64_t s = 0; s < sessions; ++s) {
      v1::DeleteSessionRequest del;
      del.set_session_id("load-" + std::to_string(round) + "-" + std::to_string(s));
      v1::DeleteSessionResponse deleted;
      Timed(&stats, "DeleteSession", [&] { return planner->DeleteSession(Deadline().get(), del, &deleted); });
    }
    loading = false;
    watch.join();
    std::cout << "round " << round + 1 << ": planner RSS peak " << std::setprecision(1) << peak << " MiB, after delete "
              << RssMiB(static_cast<pid_t>(planner_pid)) << " MiB\n";
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  stats.Print(std::cout);
  std::cout << "wall " << std::setprecision(1) << seconds << " s\n";
  if (planner_process) {
    planner_process->Stop();
    sim_process->Stop();
  }
  return stats.errors() == 0 ? 0 : 1;
}

}  // namespace save::client
