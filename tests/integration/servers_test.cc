// Both real servers on free loopback ports: health and readiness, bad requests get their
// documented codes and change nothing, the servers keep serving, `save health` works, and
// SIGTERM shuts them down cleanly.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/server_process.h"
#include "run_cli.h"
#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"

namespace save {
namespace {

using client::ServerProcess;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/* A path of this test process's own: ctest runs the tests of this binary in parallel. */
std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/servers_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class ServersTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string config = TempPath("planner.yaml");
    std::ofstream(config) << "planner:\n  max_sessions: 3\n  max_scan_points: 100000\nserver:\n  shutdown_grace_s: 2\n";
    planner_ = new ServerProcess(SAVE_PLANNER_BIN, {"--config", config}, TempPath("planner.log"));
    sim_ = new ServerProcess(SAVE_SIM_BIN, {}, TempPath("sim.log"));
    std::string error;
    ASSERT_TRUE(planner_->Start(std::chrono::seconds(30), &error)) << error;
    ASSERT_TRUE(sim_->Start(std::chrono::seconds(30), &error)) << error;
  }
  static void TearDownTestSuite() {
    delete planner_;
    delete sim_;
  }

  std::unique_ptr<v1::Planner::Stub> Planner() {
    return v1::Planner::NewStub(client::MakeChannel(planner_->address()));
  }
  std::unique_ptr<v1::Simulator::Stub> Simulator() {
    return v1::Simulator::NewStub(client::MakeChannel(sim_->address()));
  }
  static std::string HealthOf(const std::string& address, const std::string& service) {
    return client::CheckHealth(*client::MakeChannel(address), service, std::chrono::seconds(5)).status;
  }
  template <typename Call>
  static grpc::Status WithDeadline(Call call) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    return call(&context);
  }

  static ServerProcess* planner_;
  static ServerProcess* sim_;
};

ServerProcess* ServersTest::planner_ = nullptr;
ServerProcess* ServersTest::sim_ = nullptr;

TEST_F(ServersTest, BothServersAreLiveAndReady) {
  EXPECT_EQ(HealthOf(planner_->address(), ""), "SERVING");
  EXPECT_EQ(HealthOf(planner_->address(), "save.v1.Planner"), "SERVING");
  EXPECT_EQ(HealthOf(sim_->address(), ""), "SERVING");
  EXPECT_EQ(HealthOf(sim_->address(), "save.v1.Simulator"), "SERVING");
  EXPECT_EQ(HealthOf(sim_->address(), "save.v1.Planner"), "UNKNOWN_SERVICE");
}

TEST_F(ServersTest, PlannerSessionsAndTheirBadRequests) {
  auto planner = Planner();
  v1::CreateSessionResponse created;
  v1::CreateSessionRequest nan_resolution;
  nan_resolution.set_session_id("bad");
  nan_resolution.set_resolution_m(kNaN);
  grpc::Status s = WithDeadline([&](auto* c) { return planner->CreateSession(c, nan_resolution, &created); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'resolution_m': must be finite (got nan)");

  v1::CreateSessionRequest good;
  good.set_session_id("it-robot");
  s = WithDeadline([&](auto* c) { return planner->CreateSession(c, good, &created); });
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(created.resolution_m(), 0.05);
  EXPECT_EQ(created.camera().width_px(), 640u);
  s = WithDeadline([&](auto* c) { return planner->CreateSession(c, good, &created); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::ALREADY_EXISTS);

  // The rejected "bad" session was never created.
  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("bad");
  v1::SessionStats stats;
  s = WithDeadline([&](auto* c) { return planner->GetSessionStats(c, stats_request, &stats); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "field 'session_id': no session 'bad'");

  v1::NextBestViewRequest nbv;
  nbv.set_session_id("it-robot");
  nbv.mutable_robot_pose()->set_yaw(kNaN);
  v1::NextBestViewResponse decision;
  s = WithDeadline([&](auto* c) { return planner->NextBestView(c, nbv, &decision); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'robot_pose.yaw': must be finite (got nan)");
  nbv.mutable_robot_pose()->set_yaw(0.0);
  nbv.set_strategy("random");
  s = WithDeadline([&](auto* c) { return planner->NextBestView(c, nbv, &decision); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  nbv.set_strategy("s-ave");
  nbv.set_session_id("nobody");
  s = WithDeadline([&](auto* c) { return planner->NextBestView(c, nbv, &decision); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);

  v1::ExportMapRequest export_request;
  export_request.set_session_id("it-robot");
  export_request.set_format(static_cast<v1::MapFormat>(42));
  grpc::ClientContext export_context;
  auto reader = planner->ExportMap(&export_context, export_request);
  v1::ExportMapChunk piece;
  while (reader->Read(&piece)) {}
  s = reader->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'format': unknown enum value 42");

  v1::ReportOutcomeRequest outcome;
  outcome.set_session_id("it-robot");
  outcome.set_decision_id(7);
  outcome.set_outcome(v1::OUTCOME_REACHED);
  v1::ReportOutcomeResponse outcome_response;
  s = WithDeadline([&](auto* c) { return planner->ReportOutcome(c, outcome, &outcome_response); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);

  // Nothing above changed the session.
  stats_request.set_session_id("it-robot");
  s = WithDeadline([&](auto* c) { return planner->GetSessionStats(c, stats_request, &stats); });
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(stats.scans_integrated(), 0u);
  EXPECT_EQ(stats.views_reached(), 0u);

  v1::DeleteSessionRequest del;
  del.set_session_id("it-robot");
  v1::DeleteSessionResponse deleted;
  EXPECT_TRUE(WithDeadline([&](auto* c) { return planner->DeleteSession(c, del, &deleted); }).ok());
  EXPECT_EQ(WithDeadline([&](auto* c) { return planner->DeleteSession(c, del, &deleted); }).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServersTest, PlannerRefusesSessionsBeyondItsConfiguredLimit) {
  auto planner = Planner();
  std::vector<std::string> ids;
  grpc::Status s;
  for (int i = 0; i < 4; ++i) {
    v1::CreateSessionResponse created;
    s = WithDeadline([&](auto* c) { return planner->CreateSession(c, v1::CreateSessionRequest(), &created); });
    if (!s.ok()) break;
    ids.push_back(created.session_id());
  }
  EXPECT_EQ(ids.size(), 3u);  // max_sessions: 3 in the test's config file
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  for (const auto& id : ids) {
    v1::DeleteSessionRequest del;
    del.set_session_id(id);
    v1::DeleteSessionResponse deleted;
    EXPECT_TRUE(WithDeadline([&](auto* c) { return planner->DeleteSession(c, del, &deleted); }).ok());
  }
}

grpc::Status SendScan(v1::Planner::Stub& planner, const std::vector<v1::IntegrateScanRequest>& chunks) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::IntegrateScanResponse response;
  auto writer = planner.IntegrateScan(&context, &response);
  for (const auto& chunk : chunks) {
    if (!writer->Write(chunk)) break;
  }
  writer->WritesDone();
  return writer->Finish();
}

TEST_F(ServersTest, IntegrateScanRejectsMalformedStreams) {
  auto planner = Planner();
  v1::CreateSessionRequest create;
  create.set_session_id("scan-robot");
  v1::CreateSessionResponse created;
  ASSERT_TRUE(WithDeadline([&](auto* c) { return planner->CreateSession(c, create, &created); }).ok());

  v1::IntegrateScanRequest chunk;
  chunk.set_session_id("scan-robot");
  chunk.mutable_chunk()->set_frame_id("f1");
  chunk.mutable_chunk()->set_num_chunks(1);
  chunk.mutable_chunk()->mutable_sensor_pose()->mutable_position()->set_z(0.6);
  chunk.mutable_chunk()->set_xyz(std::string(24, '\0'));
  chunk.mutable_chunk()->set_instance_ids(std::string(4, '\0'));  // 2 points, 1 label
  grpc::Status s = SendScan(*planner, {chunk});
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("chunk.instance_ids"), std::string::npos);

  v1::IntegrateScanRequest oversized = chunk;
  oversized.mutable_chunk()->set_xyz(std::string(12 * 60000, '\0'));
  oversized.mutable_chunk()->set_instance_ids(std::string(4 * 60000, '\0'));
  oversized.mutable_chunk()->set_num_chunks(2);
  v1::IntegrateScanRequest second = oversized;
  second.mutable_chunk()->set_chunk_index(1);
  s = SendScan(*planner, {oversized, second});  // 120,000 points > max_scan_points 100,000
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  v1::IntegrateScanRequest unknown = chunk;
  unknown.set_session_id("ghost");
  unknown.mutable_chunk()->set_instance_ids(std::string(8, '\0'));
  EXPECT_EQ(SendScan(*planner, {unknown}).error_code(), grpc::StatusCode::NOT_FOUND);

  v1::GetSessionStatsRequest stats_request;
  stats_request.set_session_id("scan-robot");
  v1::SessionStats stats;
  ASSERT_TRUE(WithDeadline([&](auto* c) { return planner->GetSessionStats(c, stats_request, &stats); }).ok());
  EXPECT_EQ(stats.scans_integrated(), 0u);
  EXPECT_EQ(stats.points_integrated(), 0u);
  EXPECT_EQ(HealthOf(planner_->address(), "save.v1.Planner"), "SERVING");
}

TEST_F(ServersTest, SimulatorRejectsBadRequestsAndKeepsServing) {
  auto sim = Simulator();
  v1::ExecutePathRequest empty_path;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto stream = sim->ExecutePath(&context, empty_path);
  v1::ExecutePathProgress progress;
  while (stream->Read(&progress)) {}
  grpc::Status s = stream->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'path': needs at least one pose");

  v1::DriveRequest drive;
  drive.set_duration_s(kNaN);
  v1::DriveResponse driven;
  s = WithDeadline([&](auto* c) { return sim->Drive(c, drive, &driven); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "field 'duration_s': must be finite (got nan)");

  v1::GetGroundTruthRequest truth;
  truth.set_resolution_m(0.0);
  v1::GetGroundTruthResponse truth_response;
  s = WithDeadline([&](auto* c) { return sim->GetGroundTruth(c, truth, &truth_response); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::LoadWorldRequest load;
  load.set_world("prof office");
  v1::LoadWorldResponse loaded;
  s = WithDeadline([&](auto* c) { return sim->LoadWorld(c, load, &loaded); });
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  EXPECT_EQ(HealthOf(sim_->address(), "save.v1.Simulator"), "SERVING");
}

TEST_F(ServersTest, EveryRequestIsLoggedWithMethodStatusAndDuration) {
  auto planner = Planner();
  v1::DeleteSessionRequest del;
  del.set_session_id("never-existed");
  v1::DeleteSessionResponse deleted;
  WithDeadline([&](auto* c) { return planner->DeleteSession(c, del, &deleted); });
  const std::string log = ReadFile(planner_->log_path());
  EXPECT_NE(log.find("rpc /save.v1.Planner/DeleteSession NOT_FOUND "), std::string::npos) << log;
  EXPECT_NE(log.find("ms \"field 'session_id': no session 'never-existed'\""), std::string::npos) << log;
}

using testing::RunSave;

TEST_F(ServersTest, SaveHealthReportsBothServers) {
  std::string out;
  EXPECT_EQ(RunSave({"health", "--planner", planner_->address(), "--sim", sim_->address()}, &out), 0) << out;
  EXPECT_NE(out.find("readiness(save.v1.Planner) SERVING"), std::string::npos) << out;
  EXPECT_NE(out.find("readiness(save.v1.Simulator) SERVING"), std::string::npos) << out;
  // Nothing listens on port 1: not SERVING, exit 1.
  EXPECT_EQ(RunSave({"health", "--planner", "127.0.0.1:1", "--sim", "", "--timeout-s", "0.5"}, &out), 1) << out;
  EXPECT_EQ(RunSave({"health", "--bogus"}, &out), 2) << out;
  EXPECT_NE(out.find("usage: save health"), std::string::npos);
  EXPECT_EQ(RunSave({"explode"}, &out), 2);
}

TEST(ServerShutdownTest, SigtermDrainsAndExitsCleanly) {
  ServerProcess planner(SAVE_PLANNER_BIN, {}, TempPath("shutdown.log"));
  std::string error;
  ASSERT_TRUE(planner.Start(std::chrono::seconds(30), &error)) << error;
  EXPECT_EQ(client::CheckHealth(*client::MakeChannel(planner.address()), "", std::chrono::seconds(5)).status, "SERVING");
  EXPECT_EQ(planner.Stop(), 0);
  const std::string log = ReadFile(TempPath("shutdown.log"));
  EXPECT_NE(log.find("received SIGTERM"), std::string::npos) << log;
  EXPECT_NE(log.find("save-planner stopped"), std::string::npos) << log;
}

/* The environment a process started by SpawnProcess sees, one NAME=value per line. */
std::string SpawnedEnvironment(const std::string& log) {
  std::string error;
  const pid_t pid = client::SpawnProcess({"/usr/bin/env"}, log, "", &error);
  EXPECT_GT(pid, 0) << error;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return ReadFile(log);
}

TEST(SpawnProcessTest, ChildrenGetTheAllocatorTunablesUnlessSomeAreSet) {
  const char* before = std::getenv("GLIBC_TUNABLES");
  const std::string saved = before ? before : "";
  ::unsetenv("GLIBC_TUNABLES");
  std::string env = SpawnedEnvironment(TempPath("env1.log"));
  EXPECT_NE(env.find("\nGLIBC_TUNABLES=glibc.malloc.hugetlb=1:glibc.malloc.top_pad=67108864\n"), std::string::npos) << env;
  EXPECT_NE(env.find("PATH="), std::string::npos) << env;   // the rest is inherited
  ::setenv("GLIBC_TUNABLES", "glibc.malloc.arena_max=2", 1);
  env = SpawnedEnvironment(TempPath("env2.log"));
  EXPECT_NE(env.find("GLIBC_TUNABLES=glibc.malloc.arena_max=2\n"), std::string::npos) << env;
  EXPECT_EQ(env.find("hugetlb"), std::string::npos) << env;
  if (before) {
    ::setenv("GLIBC_TUNABLES", saved.c_str(), 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
}

TEST(ServerStartupTest, BadConfigFailsWithFileLineAndKey) {
  const std::string config = TempPath("bad.yaml");
  std::ofstream(config) << "planner:\n  max_sesions: 3\n";
  std::string out;
  // Under `timeout`, on a free port: should a check break, the server would serve, not hang the test.
  const std::string command = "timeout 20 " + std::string(SAVE_PLANNER_BIN) + " --listen 127.0.0.1:0 --config " + config + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), pipe)) out += buffer;
  EXPECT_EQ(WEXITSTATUS(::pclose(pipe)), 1);
  EXPECT_NE(out.find(config + ":2: unknown key 'max_sesions' in 'planner'"), std::string::npos) << out;

  // compute_threads: a key of both servers' `server:` section, and a flag.
  std::ofstream(config) << "server:\n  compute_threads: 99\n";
  for (const char* binary : {SAVE_PLANNER_BIN, SAVE_SIM_BIN}) {
    out.clear();
    pipe = ::popen(("timeout 20 " + std::string(binary) + " --listen 127.0.0.1:0 --config " + config + " 2>&1").c_str(), "r");
    while (std::fgets(buffer, sizeof(buffer), pipe)) out += buffer;
    EXPECT_EQ(WEXITSTATUS(::pclose(pipe)), 1) << binary;
    EXPECT_NE(out.find(config + ":2: 'compute_threads': must be in [0, 64]"), std::string::npos) << out;
    out.clear();
    pipe = ::popen(("timeout 20 " + std::string(binary) + " --listen 127.0.0.1:0 --compute-threads -1 2>&1").c_str(), "r");
    while (std::fgets(buffer, sizeof(buffer), pipe)) out += buffer;
    EXPECT_EQ(WEXITSTATUS(::pclose(pipe)), 2) << binary;
    EXPECT_NE(out.find("--compute-threads must be in [0, 64]"), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace save
