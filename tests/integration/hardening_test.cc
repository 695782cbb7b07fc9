// The servers as a hostile or careless client meets them: payloads that used to hang a
// thread, streams that stop halfway, readers that stop reading, cancels at the worst
// moment, load at the session limit — each answered with a clear status, changing
// nothing, and never holding up the other clients.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/relay.h"
#include "client/server_process.h"
#include "save/v1/planner.grpc.pb.h"
#include "save/v1/simulator.grpc.pb.h"

namespace save {
namespace {

using client::ServerProcess;

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/hardening_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<grpc::ClientContext> Context(int seconds = 60) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

/* A planner started with `config` (YAML text), and a simulator with prof_office loaded. */
class HardeningTest : public ::testing::Test {
 protected:
  void StartPlanner(const std::string& config) {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string path = TempPath(name + "_planner.yaml");
    std::ofstream(path) << config;
    planner_log_ = TempPath(name + "_planner.log");
    std::vector<std::string> args;
    if (!config.empty()) args = {"--config", path};
    planner_ = std::make_unique<ServerProcess>(SAVE_PLANNER_BIN, args, planner_log_);
    std::string error;
    ASSERT_TRUE(planner_->Start(std::chrono::seconds(30), &error)) << error;
    planner_channel_ = client::MakeChannel(planner_->address());
    stub_ = v1::Planner::NewStub(planner_channel_);
  }
  void StartSim(const std::string& config = "") {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::vector<std::string> args = {"--worlds", SAVE_WORLDS_DIR};
    if (!config.empty()) {
      const std::string path = TempPath(name + "_sim.yaml");
      std::ofstream(path) << config;
      args.insert(args.end(), {"--config", path});
    }
    sim_ = std::make_unique<ServerProcess>(SAVE_SIM_BIN, args, TempPath(name + "_sim.log"));
    std::string error;
    ASSERT_TRUE(sim_->Start(std::chrono::seconds(30), &error)) << error;
    sim_stub_ = v1::Simulator::NewStub(client::MakeChannel(sim_->address()));
  }
  void LoadWorld(const std::string& world) {
    v1::LoadWorldRequest request;
    request.set_world(world);
    v1::LoadWorldResponse response;
    ASSERT_TRUE(sim_stub_->LoadWorld(Context().get(), request, &response).ok());
  }
  std::vector<v1::CaptureResponse> TakeCapture() {
    std::vector<v1::CaptureResponse> capture;
    EXPECT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
    return capture;
  }
  void CreateSession(const std::string& id) {
    v1::CreateSessionRequest request;
    request.set_session_id(id);
    v1::CreateSessionResponse response;
    ASSERT_TRUE(stub_->CreateSession(Context().get(), request, &response).ok());
  }
  v1::SessionStats Stats(const std::string& id) {
    v1::GetSessionStatsRequest request;
    request.set_session_id(id);
    v1::SessionStats stats;
    EXPECT_TRUE(stub_->GetSessionStats(Context().get(), request, &stats).ok());
    return stats;
  }
  std::string Readiness() {
    return client::CheckHealth(*planner_channel_, "save.v1.Planner", std::chrono::seconds(5)).status;
  }
  /* A NextBestView that computes for a second or more: 8 views of 4000 x 1500 gain rays. */
  static v1::NextBestViewRequest HeavyDecision(const std::string& session) {
    v1::NextBestViewRequest request;
    request.set_session_id(session);
    request.mutable_robot_pose();
    request.mutable_parameters()->set_gain_rays_h(4000);
    request.mutable_parameters()->set_gain_rays_v(1500);
    request.set_planning_time_limit_s(60);
    return request;
  }

  std::unique_ptr<ServerProcess> planner_, sim_;
  std::string planner_log_;
  std::shared_ptr<grpc::Channel> planner_channel_;
  std::unique_ptr<v1::Planner::Stub> stub_;
  std::unique_ptr<v1::Simulator::Stub> sim_stub_;
};

// The resume payload that hung a planner thread in OctoMap's reader for good, its memory
// growing until the kernel killed the process.
TEST_F(HardeningTest, AHostileResumePayloadIsRefusedAndTheServerGoesOn) {
  StartPlanner("");
  v1::CreateSessionRequest request;
  request.set_session_id("victim");
  request.mutable_resume()->set_octree(std::string("# Octomap OcTree file\nid OcTree\nsize 1\nres 0.05\ndata\n") +
                                       std::string(4096, '\xFF'));
  v1::SemanticLayer layer;
  layer.set_resolution_m(0.05);
  request.mutable_resume()->set_semantic_layer(layer.SerializeAsString());
  v1::CreateSessionResponse response;
  const grpc::Status status = stub_->CreateSession(Context(20).get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("resume.octree"), std::string::npos) << status.error_message();
  EXPECT_NE(status.error_message().find("not finite"), std::string::npos) << status.error_message();
  // Nothing was created, and the server serves.
  v1::GetSessionStatsRequest stats;
  stats.set_session_id("victim");
  v1::SessionStats answer;
  EXPECT_EQ(stub_->GetSessionStats(Context().get(), stats, &answer).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Readiness(), "SERVING");
  EXPECT_EQ(planner_->Stop(), 0);
}

/* A stream that sends chunk 0 of 2 and then nothing. */
struct SilentScan {
  grpc::ClientContext context;
  v1::IntegrateScanResponse response;
  std::unique_ptr<grpc::ClientWriter<v1::IntegrateScanRequest>> writer;

  SilentScan(v1::Planner::Stub& stub, const std::string& session) {
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    writer = stub.IntegrateScan(&context, &response);
    v1::IntegrateScanRequest request;
    request.set_session_id(session);
    v1::LabelledCloudChunk* chunk = request.mutable_chunk();
    chunk->set_frame_id("silent");
    chunk->set_num_chunks(2);
    chunk->mutable_sensor_pose()->mutable_position()->set_z(0.6);
    const float xyz[3] = {1.0f, 0.0f, 0.5f};
    const uint32_t id = 0;
    chunk->set_xyz(reinterpret_cast<const char*>(xyz), sizeof xyz);
    chunk->set_instance_ids(reinterpret_cast<const char*>(&id), sizeof id);
    writer->Write(request);
  }
};

// 17 such streams held every sync-server thread: every other call got "Server Threadpool
// Exhausted" while health said SERVING.
TEST_F(HardeningTest, SilentStreamsHoldNoThreadAndEndAtTheIdleLimit) {
  StartPlanner("server:\n  stream_idle_timeout_s: 2\n");
  CreateSession("robot");
  std::vector<std::unique_ptr<SilentScan>> silent;
  for (int i = 0; i < 40; ++i) silent.push_back(std::make_unique<SilentScan>(*stub_, "robot"));
  // Everyone else is served meanwhile.
  for (int i = 0; i < 20; ++i) {
    CreateSession("other" + std::to_string(i % 3) + "_" + std::to_string(i));
    v1::GetSessionStatsRequest request;
    request.set_session_id("robot");
    v1::SessionStats stats;
    ASSERT_TRUE(stub_->GetSessionStats(Context().get(), request, &stats).ok());
    v1::DeleteSessionRequest del;
    del.set_session_id("other" + std::to_string(i % 3) + "_" + std::to_string(i));
    v1::DeleteSessionResponse deleted;
    ASSERT_TRUE(stub_->DeleteSession(Context().get(), del, &deleted).ok());
  }
  EXPECT_EQ(Readiness(), "SERVING");
  // Past the idle limit each silent stream is ended, saying why, and nothing integrated.
  for (auto& scan : silent) {
    const grpc::Status status = scan->writer->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
    EXPECT_NE(status.error_message().find("no chunk arrived for 2 s (server.stream_idle_timeout_s)"), std::string::npos)
        << status.error_message();
  }
  EXPECT_EQ(Stats("robot").scans_integrated(), 0u);
}

// With the old defaults (a thread per call, 16 of them) 16 sessions calling NextBestView
// back to back got 9-11 % RESOURCE_EXHAUSTED. Here each session has two clients (a robot
// and a monitor, say), all 32 calling at once: the calls wait for a worker, none is
// refused.
TEST_F(HardeningTest, SixteenSessionsDecidingAtOnceAreAllServedWithTheDefaults) {
  StartPlanner("");
  StartSim();
  LoadWorld("prof_office");
  const std::vector<v1::CaptureResponse> capture = TakeCapture();
  for (int s = 0; s < 16; ++s) {
    CreateSession("robot" + std::to_string(s));
    v1::IntegrateScanResponse r;
    ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot" + std::to_string(s), capture, &r).ok());
  }
  std::atomic<int> ok{0}, exhausted{0}, other{0};
  std::vector<std::thread> robots;
  for (int c = 0; c < 32; ++c) {
    robots.emplace_back([&, c] {
      auto stub = v1::Planner::NewStub(client::MakeChannel(planner_->address()));
      for (int i = 0; i < 4; ++i) {
        v1::NextBestViewRequest request;   // the default parameters: 8 x 320 x 240 gain rays
        request.set_session_id("robot" + std::to_string(c % 16));
        request.mutable_robot_pose();
        v1::NextBestViewResponse response;
        const grpc::Status status = stub->NextBestView(Context(120).get(), request, &response);
        (status.ok() ? ok : status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED ? exhausted : other)++;
      }
    });
  }
  for (auto& r : robots) r.join();
  EXPECT_EQ(exhausted.load(), 0);
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(ok.load(), 32 * 4);
}

// A server that cannot take another call says so: refused calls name the limit, readiness
// turns NOT_SERVING while the queue is full and SERVING once it drains.
TEST_F(HardeningTest, AFullCallQueueRefusesCallsAndTurnsReadinessOff) {
  StartPlanner("server:\n  workers: 1\n  max_queued_calls: 1\n");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  v1::IntegrateScanResponse r;
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", TakeCapture(), &r).ok());
  // Six heavy decisions: the first alone, so that the worker is busy with it (a second or
  // more), then five at once: one waits, which fills the queue for as long as the first
  // runs, and the others are refused. (All six at once could let the worker take the
  // first before the rest arrived, leaving the queue full for only a few milliseconds.)
  constexpr int kCalls = 6;
  std::atomic<int> ok{0}, busy{0};
  std::atomic<bool> saw_not_serving{false};
  std::atomic<int> ready{0};
  std::vector<std::thread> calls;
  for (int i = 0; i < kCalls; ++i) {
    if (i == 1) std::this_thread::sleep_for(std::chrono::milliseconds(300));   // the first is running
    calls.emplace_back([&, i] {
      auto stub = v1::Planner::NewStub(client::MakeChannel(planner_->address()));
      v1::NextBestViewResponse response;
      if (i > 0) {
        for (++ready; ready.load() < kCalls - 1;) std::this_thread::yield();   // the five go out together
      }
      const grpc::Status status = stub->NextBestView(Context(120).get(), HeavyDecision("robot"), &response);
      if (status.ok()) ++ok;
      if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED &&
          status.error_message().find("server.max_queued_calls") != std::string::npos) {
        ++busy;
      }
    });
  }
  for (int i = 0; i < 400 && ok.load() + busy.load() < kCalls; ++i) {
    if (Readiness() == "NOT_SERVING") saw_not_serving = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  for (auto& c : calls) c.join();
  EXPECT_GE(busy.load(), 2);
  EXPECT_EQ(ok.load() + busy.load(), kCalls);
  EXPECT_TRUE(saw_not_serving.load());
  std::string after;
  for (int i = 0; i < 100 && (after = Readiness()) != "SERVING"; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(after, "SERVING");
}

// A client that cancels after its last chunk (before closing its side) used to get the
// cloud integrated anyway, so retrying on CANCELLED integrated it twice.
TEST_F(HardeningTest, AScanCancelledBeforeItsStreamClosedIsNotIntegrated) {
  StartPlanner("");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  const std::vector<v1::CaptureResponse> capture = TakeCapture();
  for (int attempt = 0; attempt < 5; ++attempt) {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    auto writer = stub_->IntegrateScan(&context, &response);
    for (const v1::CaptureResponse& message : capture) {
      v1::IntegrateScanRequest request;
      request.set_session_id("robot");
      *request.mutable_chunk() = message.chunk();
      ASSERT_TRUE(writer->Write(request));
    }
    // Let every chunk reach the server (Write only queues it), then cancel before closing.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    context.TryCancel();
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  for (int i = 0; i < 20; ++i) {   // the server has long seen the cancels: nothing lands later
    ASSERT_EQ(Stats("robot").scans_integrated(), 0u);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
}

TEST_F(HardeningTest, ARetriedScanIdIsAcknowledgedWithoutIntegratingTwice) {
  StartPlanner("");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  std::vector<v1::CaptureResponse> capture = TakeCapture();
  v1::IntegrateScanResponse first, second, other;
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", &capture, "frame-1", &first).ok());
  const v1::SessionStats after_first = Stats("robot");
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", &capture, "frame-1", &second).ok());
  EXPECT_FALSE(first.already_applied());
  EXPECT_TRUE(second.already_applied());
  EXPECT_EQ(second.points_integrated(), first.points_integrated());   // the first time's result
  EXPECT_EQ(second.voxels_changed(), first.voxels_changed());
  const v1::SessionStats after_second = Stats("robot");
  EXPECT_EQ(after_second.scans_integrated(), 1u);
  EXPECT_EQ(after_second.map_checksum(), after_first.map_checksum());
  // Another id is another scan; an id that changes within a stream is refused.
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", &capture, "frame-2", &other).ok());
  EXPECT_FALSE(other.already_applied());
  EXPECT_EQ(Stats("robot").scans_integrated(), 2u);
  grpc::ClientContext context;
  v1::IntegrateScanResponse response;
  auto writer = stub_->IntegrateScan(&context, &response);
  for (size_t i = 0; i < capture.size(); ++i) {
    v1::IntegrateScanRequest request;
    request.set_session_id("robot");
    request.set_scan_id(i == 0 ? "a" : "b");
    *request.mutable_chunk() = capture[i].chunk();
    if (!writer->Write(request)) break;
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("field 'scan_id': changed within the stream ('a', then 'b')"), std::string::npos)
      << status.error_message();
}

// A decision that ran out of time used to mark objects processed (0 -> 6 in prof_office).
TEST_F(HardeningTest, AFailedOrCancelledDecisionLeavesTheSessionAsItWas) {
  StartPlanner("");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  v1::IntegrateScanResponse r;
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", TakeCapture(), &r).ok());
  const v1::SessionStats before = Stats("robot");
  ASSERT_GT(before.objects_known(), 2u);
  // Out of planning time.
  v1::NextBestViewRequest timed = HeavyDecision("robot");
  timed.set_planning_time_limit_s(0.05);
  v1::NextBestViewResponse response;
  grpc::Status status = stub_->NextBestView(Context().get(), timed, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_NE(status.error_message().find("nothing changed"), std::string::npos) << status.error_message();
  // The client's own deadline.
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(300));
  status = stub_->NextBestView(&context, HeavyDecision("robot"), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));   // the server's side of it has ended too
  const v1::SessionStats after = Stats("robot");
  EXPECT_EQ(after.objects_processed(), before.objects_processed());
  EXPECT_EQ(after.decisions(), before.decisions());
  // The next decision is the session's first: no decision was opened on the way.
  v1::NextBestViewRequest quick;
  quick.set_session_id("robot");
  quick.mutable_robot_pose();
  ASSERT_TRUE(stub_->NextBestView(Context().get(), quick, &response).ok());
  EXPECT_EQ(response.decision_id(), 1u);
}

// Points of an object without a class made a nameless object that no export of the
// session could be resumed with.
TEST_F(HardeningTest, PointsOfAnIdWithoutAClassAreRefusedNamingTheField) {
  StartPlanner("");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  std::vector<v1::CaptureResponse> capture = TakeCapture();
  for (auto& message : capture) message.mutable_chunk()->mutable_instance_classes()->clear();
  v1::IntegrateScanResponse r;
  const grpc::Status status = client::IntegrateCapture(*stub_, "robot", capture, &r);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("field 'chunk.instance_classes': has no class for instance id"), std::string::npos)
      << status.error_message();
  EXPECT_EQ(Stats("robot").scans_integrated(), 0u);
  EXPECT_EQ(Stats("robot").objects_known(), 0u);
}

TEST_F(HardeningTest, ClientStringsCannotForgeLogLinesNorLearnServerPaths) {
  StartPlanner("");
  StartSim();
  v1::GetSessionStatsRequest request;
  request.set_session_id("x\n2026-01-01T00:00:00.000Z I forged line");
  v1::SessionStats stats;
  const grpc::Status status = stub_->GetSessionStats(Context().get(), request, &stats);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("'x\\x0a2026"), std::string::npos) << status.error_message();
  EXPECT_EQ(planner_->Stop(), 0);
  const std::string log = ReadFile(planner_log_);
  EXPECT_EQ(log.find("\n2026-01-01T00:00:00.000Z I forged line"), std::string::npos) << log;
  EXPECT_NE(log.find("x\\x0a2026-01-01"), std::string::npos) << log;

  v1::LoadWorldRequest load;
  load.set_world("nowhere");
  v1::LoadWorldResponse loaded;
  const grpc::Status missing = sim_stub_->LoadWorld(Context().get(), load, &loaded);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(missing.error_message().find(SAVE_WORLDS_DIR), std::string::npos) << missing.error_message();
  EXPECT_NE(missing.error_message().find("known: "), std::string::npos) << missing.error_message();
}

TEST_F(HardeningTest, ServerChosenSessionIdsCannotBeGuessed) {
  StartPlanner("");
  std::set<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    v1::CreateSessionResponse response;
    ASSERT_TRUE(stub_->CreateSession(Context().get(), v1::CreateSessionRequest(), &response).ok());
    EXPECT_EQ(response.session_id().size(), 32u);
    EXPECT_EQ(response.session_id().find_first_not_of("0123456789abcdef"), std::string::npos) << response.session_id();
    ids.insert(response.session_id());
  }
  EXPECT_EQ(ids.size(), 3u);
}

TEST_F(HardeningTest, ASessionOverItsMemoryBudgetRefusesScansNamingTheLimit) {
  StartPlanner("planner:\n  max_session_memory_mib: 2\n");   // a prof_office spin takes about 3.7 MB
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  grpc::Status status;
  for (int turn = 0; turn < 12 && status.ok(); ++turn) {
    v1::ExecutePathRequest spin;
    v1::Pose2D* p = spin.add_path();
    p->set_yaw(0.6 * (turn + 1));
    spin.set_no_captures(true);
    grpc::ClientContext context;
    auto reader = sim_stub_->ExecutePath(&context, spin);
    v1::ExecutePathProgress progress;
    while (reader->Read(&progress)) {}
    ASSERT_TRUE(reader->Finish().ok());
    const v1::SessionStats before = Stats("robot");
    v1::IntegrateScanResponse r;
    status = client::IntegrateCapture(*stub_, "robot", TakeCapture(), &r);
    if (!status.ok()) {
      EXPECT_EQ(Stats("robot").map_checksum(), before.map_checksum());   // refused: nothing changed
    }
  }
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_NE(status.error_message().find("planner.max_session_memory_mib"), std::string::npos) << status.error_message();
}

// Shutdown with silent streams and a long decision in flight: done within the grace
// period plus a second, as the drain cancels what is left.
TEST_F(HardeningTest, ShutdownEndsWhateverIsInFlight) {
  StartPlanner("server:\n  shutdown_grace_s: 1\n");
  StartSim();
  LoadWorld("prof_office");
  CreateSession("robot");
  v1::IntegrateScanResponse r;
  ASSERT_TRUE(client::IntegrateCapture(*stub_, "robot", TakeCapture(), &r).ok());
  std::vector<std::unique_ptr<SilentScan>> silent;
  for (int i = 0; i < 8; ++i) silent.push_back(std::make_unique<SilentScan>(*stub_, "robot"));
  std::thread decision([&] {
    v1::NextBestViewResponse response;
    stub_->NextBestView(Context(120).get(), HeavyDecision("robot"), &response);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // Stop() sends SIGTERM and kills after 10 s: 0 means the planner drained and exited by
  // itself, 1 that it gave up at grace + 1 s and exited all the same; a kill would be 137.
  const int code = planner_->Stop(std::chrono::seconds(10));
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer a decision runs ~10 times slower and may not notice its
  // cancellation within the 1 s grace: the hard limit is what must hold.
  EXPECT_TRUE(code == 0 || code == 1) << code;
#else
  EXPECT_EQ(code, 0);
#endif
  decision.join();
  for (auto& scan : silent) EXPECT_FALSE(scan->writer->Finish().ok());
}

// A reader that comes back after the idle limit: the write it had left pending completes
// after the stream was ended, which must neither start another production on the ended
// stream (a use after free, found in review) nor disturb the simulator.
TEST_F(HardeningTest, AReaderBackAfterTheIdleLimitFindsItsStreamEndedAndTheServerWell) {
  StartSim("server:\n  stream_idle_timeout_s: 1\n");
  LoadWorld("unit_room");
  for (int attempt = 0; attempt < 3; ++attempt) {
    v1::ExecutePathRequest request;
    request.add_path()->set_x(attempt % 2 ? 1.5 : -1.5);
    request.set_capture_rate_hz(20);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    auto reader = sim_stub_->ExecutePath(&context, request);
    v1::ExecutePathProgress progress;
    ASSERT_TRUE(reader->Read(&progress));
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));
    while (reader->Read(&progress)) {}
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  }
  v1::ResetResponse reset;
  EXPECT_TRUE(sim_stub_->Reset(Context(10).get(), v1::ResetRequest(), &reset).ok());
  std::vector<v1::CaptureResponse> capture;
  EXPECT_TRUE(client::TakeCapture(*sim_stub_, &capture, std::chrono::seconds(10)).ok());
}

TEST_F(HardeningTest, ScansStillArrivingAreBufferedUpToTheirLimit) {
  StartPlanner("planner:\n  max_buffered_scan_mib: 1\n");
  CreateSession("robot");
  // Two streams each holding a chunk of 0.6 MB: the second is one too many.
  const auto open = [&](grpc::ClientContext* context, v1::IntegrateScanResponse* response) {
    auto writer = stub_->IntegrateScan(context, response);
    v1::IntegrateScanRequest request;
    request.set_session_id("robot");
    v1::LabelledCloudChunk* chunk = request.mutable_chunk();
    chunk->set_frame_id("big");
    chunk->set_num_chunks(2);
    chunk->mutable_sensor_pose()->mutable_position()->set_z(0.6);
    const size_t points = 40000;   // 16 bytes each
    chunk->set_xyz(std::string(12 * points, '\0'));
    chunk->set_instance_ids(std::string(4 * points, '\0'));
    writer->Write(request);
    return writer;
  };
  grpc::ClientContext first_context, second_context;
  v1::IntegrateScanResponse first_response, second_response;
  auto first = open(&first_context, &first_response);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));   // the first chunk is buffered
  auto second = open(&second_context, &second_response);
  const grpc::Status refused = second->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_NE(refused.error_message().find("planner.max_buffered_scan_mib"), std::string::npos) << refused.error_message();
  first_context.TryCancel();
  first->Finish();
  // With the first stream gone its bytes are free again.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  grpc::ClientContext third_context;
  v1::IntegrateScanResponse third_response;
  auto third = open(&third_context, &third_response);
  third->WritesDone();
  const grpc::Status incomplete = third->Finish();
  EXPECT_EQ(incomplete.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << incomplete.error_message();   // 1 of 2 chunks
}

// The first chunk reserves the whole cloud it announces only as the buffer budget allows,
// so a client's word costs what its bytes would.
TEST_F(HardeningTest, TheCloudAFirstChunkAnnouncesIsChargedToTheScanBufferLimit) {
  StartPlanner("planner:\n  max_buffered_scan_mib: 2\n");
  CreateSession("robot");
  const auto open = [&](grpc::ClientContext* context, v1::IntegrateScanResponse* response, uint32_t num_chunks,
                        size_t points) {
    auto writer = stub_->IntegrateScan(context, response);
    v1::IntegrateScanRequest request;
    request.set_session_id("robot");
    v1::LabelledCloudChunk* chunk = request.mutable_chunk();
    chunk->set_frame_id("big");
    chunk->set_num_chunks(num_chunks);
    chunk->mutable_sensor_pose()->mutable_position()->set_z(0.6);
    chunk->set_xyz(std::string(12 * points, '\0'));
    chunk->set_instance_ids(std::string(4 * points, '\0'));
    writer->Write(request);
    return writer;
  };
  // 20,000 points (0.32 MB) announcing 4 chunks: 1.28 MB is reserved of the 2 MiB.
  grpc::ClientContext first_context, second_context, third_context;
  v1::IntegrateScanResponse first_response, second_response, third_response;
  auto first = open(&first_context, &first_response, 4, 20000);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // 56,250 more points (0.9 MB): 2.18 MB in all, over the limit; the 0.32 MB that arrived
  // and these would have fitted.
  auto second = open(&second_context, &second_response, 1, 56250);
  const grpc::Status refused = second->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  // An announcement the budget cannot take is not reserved: 0.32 MB announcing 4096
  // chunks leaves room for the next stream's 0.32 MB.
  first_context.TryCancel();
  first->Finish();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto big = open(&third_context, &third_response, 4096, 20000);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  grpc::ClientContext fourth_context;
  v1::IntegrateScanResponse fourth_response;
  auto fourth = open(&fourth_context, &fourth_response, 1, 20000);
  fourth->WritesDone();
  const grpc::Status fitted = fourth->Finish();
  EXPECT_TRUE(fitted.ok()) << fitted.error_message();   // a complete cloud of one chunk
  third_context.TryCancel();
  big->Finish();
}

// A reader that stopped reading an ExecutePath stream froze the simulator for everyone.
TEST_F(HardeningTest, AStalledPathReaderHoldsUpNoOneAndIsEndedAtTheIdleLimit) {
  StartSim("server:\n  stream_idle_timeout_s: 2\n");
  LoadWorld("unit_room");
  v1::ExecutePathRequest request;
  request.add_path()->set_x(-1.5);
  request.set_capture_rate_hz(20);   // 200 captures of 4 MB: far more than any stream window holds
  grpc::ClientContext stalled;
  stalled.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto reader = sim_stub_->ExecutePath(&stalled, request);
  v1::ExecutePathProgress progress;
  ASSERT_TRUE(reader->Read(&progress));   // the motion runs; now this client stops reading
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::vector<v1::CaptureResponse> capture;
  EXPECT_TRUE(client::TakeCapture(*sim_stub_, &capture, std::chrono::seconds(10)).ok());
  v1::ResetResponse reset;
  EXPECT_TRUE(sim_stub_->Reset(Context(10).get(), v1::ResetRequest(), &reset).ok());
  EXPECT_EQ(reset.robot_pose().x(), 0.0);
  // The stalled stream: what was sent before, then its end.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  bool aborted = false;
  while (reader->Read(&progress)) {
    if (progress.has_result()) aborted = progress.result().outcome() == v1::MOTION_OUTCOME_ABORTED;
  }
  const grpc::Status status = reader->Finish();
  EXPECT_TRUE(aborted || status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  if (!status.ok()) {
    EXPECT_NE(status.error_message().find("read nothing for 2 s"), std::string::npos) << status.error_message();
  }
  // The robot is free: a new motion runs to its end.
  v1::DriveRequest drive;
  drive.set_duration_s(0.5);
  drive.set_linear_mps(0.1);
  v1::DriveResponse driven;
  ASSERT_TRUE(sim_stub_->Drive(Context().get(), drive, &driven).ok());
  EXPECT_EQ(driven.result().outcome(), v1::MOTION_OUTCOME_REACHED);
}

}  // namespace
}  // namespace save
