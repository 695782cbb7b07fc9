// save-sim through gRPC: every RPC on the shipped worlds, its bad-request codes, and a
// capture through the service equal to the library's.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/server_process.h"
#include "save/v1/simulator.grpc.pb.h"
#include "sim/simulator.h"
#include "sim/world/world_loader.h"

namespace save {
namespace {

class SimServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<client::ServerProcess>(
        SAVE_SIM_BIN, std::vector<std::string>{"--worlds", SAVE_WORLDS_DIR},
        // One log (and port file) per test: ctest runs tests of this binary in parallel.
        std::string(::testing::TempDir()) + "/sim_service_test_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log");
    std::string error;
    ASSERT_TRUE(server_->Start(std::chrono::seconds(30), &error)) << error;
    stub_ = v1::Simulator::NewStub(client::MakeChannel(server_->address()));
  }

  std::unique_ptr<grpc::ClientContext> Context() {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return context;
  }

  grpc::Status Load(const std::string& world, v1::LoadWorldResponse* response) {
    v1::LoadWorldRequest request;
    request.set_world(world);
    return stub_->LoadWorld(Context().get(), request, response);
  }

  /* The capture's messages and their joined cloud. */
  grpc::Status Capture(std::vector<v1::CaptureResponse>* messages, std::vector<float>* xyz, std::vector<uint32_t>* ids) {
    auto context = Context();
    auto reader = stub_->Capture(context.get(), v1::CaptureRequest());
    v1::CaptureResponse message;
    while (reader->Read(&message)) {
      messages->push_back(message);
      const size_t n = message.chunk().xyz().size() / 12;
      const size_t old = ids->size();
      xyz->resize(3 * (old + n));
      ids->resize(old + n);
      std::memcpy(xyz->data() + 3 * old, message.chunk().xyz().data(), 12 * n);
      std::memcpy(ids->data() + old, message.chunk().instance_ids().data(), 4 * n);
    }
    return reader->Finish();
  }

  std::unique_ptr<client::ServerProcess> server_;
  std::unique_ptr<v1::Simulator::Stub> stub_;
};

TEST_F(SimServiceTest, ListsTheShippedWorlds) {
  v1::ListWorldsResponse worlds;
  ASSERT_TRUE(stub_->ListWorlds(Context().get(), v1::ListWorldsRequest(), &worlds).ok());
  std::map<std::string, uint32_t> counts;
  for (const auto& w : worlds.worlds()) counts[w.name()] = w.num_objects();
  EXPECT_EQ(counts, (std::map<std::string, uint32_t>{{"apartment_4", 18}, {"phd_office", 18}, {"prof_office", 12},
                                                     {"rococolab", 17}, {"test_apartment_2", 7}, {"unit_room", 3}}));
}

TEST_F(SimServiceTest, CallsBeforeAWorldIsLoadedAndUnknownWorlds) {
  std::vector<v1::CaptureResponse> messages;
  std::vector<float> xyz;
  std::vector<uint32_t> ids;
  const grpc::Status s = Capture(&messages, &xyz, &ids);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(s.error_message(), "no world is loaded: call LoadWorld first");
  v1::ResetResponse reset;
  EXPECT_EQ(stub_->Reset(Context().get(), v1::ResetRequest(), &reset).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  v1::LoadWorldResponse loaded;
  const grpc::Status unknown = Load("atlantis", &loaded);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(unknown.error_message().find("field 'world': no world 'atlantis'"), std::string::npos);
  EXPECT_NE(unknown.error_message().find("prof_office"), std::string::npos);   // lists the known ones
}

TEST_F(SimServiceTest, ACaptureThroughTheServiceEqualsTheLibrarys) {
  v1::LoadWorldResponse loaded;
  ASSERT_TRUE(Load("prof_office", &loaded).ok());
  EXPECT_EQ(loaded.objects_size(), 12);
  EXPECT_EQ(loaded.objects(0).name(), "prof_office_shelf");
  EXPECT_EQ(loaded.objects(0).class_name(), "shelf");
  EXPECT_EQ(loaded.camera().width_px(), 640u);
  EXPECT_NEAR(loaded.camera().height_m(), 0.6, 1e-12);

  std::vector<v1::CaptureResponse> messages;
  std::vector<float> xyz;
  std::vector<uint32_t> ids;
  ASSERT_TRUE(Capture(&messages, &xyz, &ids).ok());
  ASSERT_GE(messages.size(), 2u);
  const v1::CaptureResponse& first = messages.front();
  EXPECT_EQ(first.laser().ranges_size(), 512);
  EXPECT_EQ(first.chunk().num_chunks(), messages.size());
  EXPECT_NEAR(first.chunk().sensor_pose().position().z(), 0.6, 1e-9);
  EXPECT_EQ(first.sim_time_s(), 0.0);

  sim::Simulator library;
  std::string error;
  ASSERT_TRUE(library.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml"), &error)) << error;
  const sim::CaptureData& expected = library.Capture(true);
  EXPECT_EQ(xyz, expected.image.xyz_W);
  EXPECT_EQ(ids, expected.image.point_ids);
  // Every labelled id comes with its class.
  for (const uint32_t id : ids) {
    if (id != 0) {
      EXPECT_TRUE(first.chunk().instance_classes().count(id)) << id;
    }
  }
}

TEST_F(SimServiceTest, ExecutePathStreamsPosesCapturesAndTheOutcome) {
  v1::LoadWorldResponse loaded;
  ASSERT_TRUE(Load("unit_room", &loaded).ok());
  v1::ExecutePathRequest request;
  auto* goal = request.add_path();
  goal->set_x(-0.5);
  goal->set_y(0.5);
  goal->set_yaw(1.0);
  auto context = Context();
  auto reader = stub_->ExecutePath(context.get(), request);
  v1::ExecutePathProgress progress;
  int poses = 0, capture_messages = 0;
  v1::MotionResult result;
  double last_time = 0;
  while (reader->Read(&progress)) {
    EXPECT_GE(progress.sim_time_s(), last_time);
    last_time = progress.sim_time_s();
    if (progress.has_pose()) ++poses;
    if (progress.has_capture()) ++capture_messages;
    if (progress.has_result()) result = progress.result();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(result.outcome(), v1::MOTION_OUTCOME_REACHED) << result.detail();
  EXPECT_NEAR(result.final_pose().x(), -0.5, 1e-6);
  EXPECT_NEAR(result.final_pose().yaw(), 1.0, 1e-6);
  EXPECT_NEAR(result.travelled_m(), std::hypot(0.5, 0.5), 1e-6);
  EXPECT_GT(poses, 10);
  EXPECT_GE(capture_messages, 5 * 2);   // >= 5 captures at 1 Hz over ~7 s, each >= 2 chunks
  v1::ResetResponse reset;
  ASSERT_TRUE(stub_->Reset(Context().get(), v1::ResetRequest(), &reset).ok());
  EXPECT_EQ(reset.sim_time_s(), 0.0);
}

TEST_F(SimServiceTest, ABlockedPathEndsInCollisionAndDriveAndTruthWork) {
  v1::LoadWorldResponse loaded;
  ASSERT_TRUE(Load("unit_room", &loaded).ok());
  v1::ExecutePathRequest request;
  request.add_path()->set_x(-4.0);   // through the west wall
  request.set_no_captures(true);
  auto context = Context();
  auto reader = stub_->ExecutePath(context.get(), request);
  v1::ExecutePathProgress progress;
  v1::MotionResult result;
  while (reader->Read(&progress)) {
    if (progress.has_result()) result = progress.result();
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(result.outcome(), v1::MOTION_OUTCOME_COLLISION);
  EXPECT_NE(result.detail().find("a wall"), std::string::npos) << result.detail();

  v1::DriveRequest drive;
  drive.set_angular_radps(1.0);
  drive.set_duration_s(2.0);
  v1::DriveResponse driven;
  ASSERT_TRUE(stub_->Drive(Context().get(), drive, &driven).ok());
  EXPECT_EQ(driven.result().outcome(), v1::MOTION_OUTCOME_REACHED);

  v1::GetGroundTruthRequest truth;
  truth.set_resolution_m(0.05);
  truth.set_include_keys(true);
  v1::GetGroundTruthResponse answer;
  ASSERT_TRUE(stub_->GetGroundTruth(Context().get(), truth, &answer).ok());
  ASSERT_EQ(answer.objects_size(), 3);
  for (const auto& o : answer.objects()) {
    EXPECT_GT(o.voxel_count(), 50u) << o.name();
    EXPECT_EQ(o.keys().size(), 6 * o.voxel_count());
  }
  truth.add_instance_ids(99);
  EXPECT_EQ(stub_->GetGroundTruth(Context().get(), truth, &answer).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(SimServiceTest, CancellingExecutePathStopsTheRobotWhereItIs) {
  v1::LoadWorldResponse loaded;
  ASSERT_TRUE(Load("unit_room", &loaded).ok());
  // With a capture every sim second the 12.5 s motion takes the server most of a second
  // of wall time, so the cancel arrives while it drives.
  v1::ExecutePathRequest request;
  request.add_path()->set_x(-1.5);
  grpc::ClientContext context;
  auto reader = stub_->ExecutePath(&context, request);
  v1::ExecutePathProgress progress;
  ASSERT_TRUE(reader->Read(&progress));   // the first pose
  context.TryCancel();
  while (reader->Read(&progress)) {}
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  // The server is free again and the robot is somewhere short of the goal.
  v1::DriveRequest drive;
  drive.set_duration_s(0.1);
  v1::DriveResponse driven;
  ASSERT_TRUE(stub_->Drive(Context().get(), drive, &driven).ok());
  EXPECT_GT(driven.result().final_pose().x(), -1.5 + 0.01);
}

/* A simulator serving a directory of Gazebo worlds: the reader behind ListWorlds and
   LoadWorld, a world whose mesh is missing refused without harm, and --stand-in-boxes. */
TEST(SimServiceSdfTest, ServesGazeboWorldsAndRefusesABrokenOneUnharmed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("sim_service_sdf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string sdf = std::string(SAVE_TEST_DATA_DIR) + "/sdf";
  fs::copy(sdf, dir, fs::copy_options::recursive);
  // broken.world: small_room with its crate's mesh gone.
  {
    std::ifstream in(sdf + "/small_room.world");
    std::stringstream text;
    text << in.rdbuf();
    std::string world = text.str();
    for (size_t at; (at = world.find("crate/meshes/crate.obj")) != std::string::npos;) world.replace(at, 22, "crate/meshes/gone.dae");
    std::ofstream(dir / "broken.world") << world;
  }
  std::ofstream(dir / "boxes.csv") << "crate,-0.2,-0.2,0,0.2,0.2,0.4\n";
  // hostile.world: a class list whose key is a list (yaml-cpp throws on reading it).
  fs::copy_file(dir / "small_room.world", dir / "hostile.world");
  std::ofstream(dir / "hostile.classes.yaml") << "? [a, b]\n: chair\n";
  for (const bool stand_ins : {false, true}) {
    std::vector<std::string> args = {"--worlds", dir.string()};
    if (stand_ins) args.insert(args.end(), {"--stand-in-boxes", (dir / "boxes.csv").string()});
    client::ServerProcess server(SAVE_SIM_BIN, args, (dir / ("sim" + std::to_string(stand_ins) + ".log")).string());
    std::string error;
    ASSERT_TRUE(server.Start(std::chrono::seconds(30), &error)) << error;
    auto stub = v1::Simulator::NewStub(client::MakeChannel(server.address()));
    const auto context = [] {
      auto c = std::make_unique<grpc::ClientContext>();
      c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      return c;
    };
    // Both are listed: the scan reads no mesh. In broken.world the room is not named after
    // the file, so it is an object too.
    v1::ListWorldsResponse worlds;
    ASSERT_TRUE(stub->ListWorlds(context().get(), v1::ListWorldsRequest(), &worlds).ok());
    std::map<std::string, uint32_t> counts;
    for (const auto& w : worlds.worlds()) counts[w.name()] = w.num_objects();
    EXPECT_EQ(counts, (std::map<std::string, uint32_t>{{"broken", 6}, {"small_room", 5}}));   // not hostile
    v1::LoadWorldRequest hostile;
    hostile.set_world("hostile");
    v1::LoadWorldResponse unloaded;
    EXPECT_EQ(stub->LoadWorld(context().get(), hostile, &unloaded).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    v1::LoadWorldRequest load;
    v1::LoadWorldResponse loaded;
    load.set_world("broken");
    const grpc::Status broken = stub->LoadWorld(context().get(), load, &loaded);
    if (!stand_ins) {
      EXPECT_EQ(broken.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
      EXPECT_NE(broken.error_message().find("the file of world 'broken' is malformed"), std::string::npos) << broken.error_message();
    } else {
      EXPECT_TRUE(broken.ok()) << broken.error_message();
    }
    // The good world loads, its objects and classes from the file, and a capture from the
    // spawn at the room's centre sees the walls (instance 0) and objects.
    load.set_world("small_room");
    loaded.Clear();
    ASSERT_TRUE(stub->LoadWorld(context().get(), load, &loaded).ok());
    ASSERT_EQ(loaded.objects_size(), 5);
    EXPECT_EQ(loaded.objects(0).name(), "table_1");
    EXPECT_EQ(loaded.objects(0).class_name(), "table");
    EXPECT_NEAR(loaded.bounds().max().z(), 2.5, 1e-9);
    auto capture_context = context();
    auto reader = stub->Capture(capture_context.get(), v1::CaptureRequest());
    v1::CaptureResponse message;
    std::set<uint32_t> seen;
    while (reader->Read(&message)) {
      const size_t n = message.chunk().instance_ids().size() / 4;
      for (size_t i = 0; i < n; ++i) {
        uint32_t id;
        std::memcpy(&id, message.chunk().instance_ids().data() + 4 * i, 4);
        seen.insert(id);
      }
    }
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_TRUE(seen.count(0));   // the walls
    EXPECT_GE(seen.size(), 2u);   // and at least one object ahead (+x: the table)
  }
  // A --model-path that is no directory stops the server before it serves.
  client::ServerProcess bad(SAVE_SIM_BIN, {"--worlds", dir.string(), "--model-path", (dir / "nowhere").string()},
                            (dir / "bad.log").string());
  std::string error;
  EXPECT_FALSE(bad.Start(std::chrono::seconds(30), &error));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace save
