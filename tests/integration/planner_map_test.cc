// A capture from save-sim integrated through save-planner: the objects it saw appear in
// ListObjects with their classes and boxes; bad streams change nothing; an exported map
// resumes into an identical session; sessions integrate concurrently; QueryVoxels answers
// what the .bt export says of each voxel.
#include <cstring>
#include <sstream>
#include <thread>

#include <octomap/OcTree.h>

#include <gtest/gtest.h>

#include "common/voxel_key.h"
#include "two_servers.h"

namespace save {
namespace {

class PlannerMapTest : public testing::TwoServersTest {
 protected:
  v1::SessionStats Stats(const std::string& id) {
    v1::GetSessionStatsRequest request;
    request.set_session_id(id);
    v1::SessionStats stats;
    EXPECT_TRUE(planner_stub_->GetSessionStats(Context().get(), request, &stats).ok());
    return stats;
  }
  std::string Export(const std::string& id, v1::MapFormat format) {
    v1::ExportMapRequest request;
    request.set_session_id(id);
    request.set_format(format);
    auto context = Context();
    auto reader = planner_stub_->ExportMap(context.get(), request);
    std::string bytes;
    v1::ExportMapChunk chunk;
    while (reader->Read(&chunk)) bytes += chunk.data();
    EXPECT_TRUE(reader->Finish().ok());
    return bytes;
  }
  grpc::Status Query(const std::string& id, const std::string& keys, v1::QueryVoxelsResponse* answer) {
    v1::QueryVoxelsRequest request;
    request.set_session_id(id);
    request.set_keys(keys);
    return planner_stub_->QueryVoxels(Context().get(), request, answer);
  }
};

std::string PackKey(uint16_t x, uint16_t y, uint16_t z) {
  std::string packed;
  AppendPackedKey({x, y, z}, &packed);
  return packed;
}

TEST_F(PlannerMapTest, ACaptureShowsItsObjectsWithClassesAndBoxes) {
  const v1::LoadWorldResponse world = LoadWorld("prof_office");
  CreateSession("robot");
  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &integrated).ok());
  EXPECT_EQ(integrated.points_integrated(), 640u * 480u);
  EXPECT_GT(integrated.voxels_changed(), 10000u);
  EXPECT_GE(integrated.new_object_ids_size(), 3);

  v1::ListObjectsRequest list;
  list.set_session_id("robot");
  v1::ListObjectsResponse objects;
  ASSERT_TRUE(planner_stub_->ListObjects(Context().get(), list, &objects).ok());
  ASSERT_EQ(objects.objects_size(), integrated.new_object_ids_size());
  for (const v1::ObjectInfo& o : objects.objects()) {
    const v1::WorldObject* truth = nullptr;
    for (const auto& w : world.objects()) {
      if (w.instance_id() == o.instance_id()) truth = &w;
    }
    ASSERT_NE(truth, nullptr) << o.instance_id();
    EXPECT_EQ(o.class_name(), truth->class_name());
    EXPECT_EQ(o.captures_seen(), 1u);
    if (o.occupied_voxels() == 0) continue;
    // What was seen lies within the object's true box, give or take a voxel.
    const double tol = 0.05 + 1e-6;
    EXPECT_GE(o.box().min().x(), truth->box().min().x() - tol) << truth->name();
    EXPECT_GE(o.box().min().y(), truth->box().min().y() - tol) << truth->name();
    EXPECT_GE(o.box().min().z(), truth->box().min().z() - tol) << truth->name();
    EXPECT_LE(o.box().max().x(), truth->box().max().x() + tol) << truth->name();
    EXPECT_LE(o.box().max().y(), truth->box().max().y() + tol) << truth->name();
    EXPECT_LE(o.box().max().z(), truth->box().max().z() + tol) << truth->name();
  }
  const v1::SessionStats stats = Stats("robot");
  EXPECT_EQ(stats.scans_integrated(), 1u);
  EXPECT_GT(stats.occupied_voxels(), 1000u);
  EXPECT_EQ(stats.objects_known(), static_cast<uint32_t>(objects.objects_size()));
}

TEST_F(PlannerMapTest, BadStreamsChangeNothing) {
  LoadWorld("unit_room");
  CreateSession("robot");
  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &integrated).ok());
  const uint64_t checksum = Stats("robot").map_checksum();
  ASSERT_GE(capture.size(), 2u);

  const auto expect_rejected = [&](std::vector<v1::CaptureResponse> messages, grpc::StatusCode code, const std::string& field) {
    v1::IntegrateScanResponse r;
    const grpc::Status s = client::IntegrateCapture(*planner_stub_, "robot", messages, &r);
    EXPECT_EQ(s.error_code(), code) << s.error_message();
    EXPECT_NE(s.error_message().find(field), std::string::npos) << s.error_message();
    EXPECT_EQ(Stats("robot").map_checksum(), checksum);
    EXPECT_EQ(Stats("robot").scans_integrated(), 1u);
  };
  auto missing = capture;
  missing.pop_back();
  expect_rejected(missing, grpc::StatusCode::INVALID_ARGUMENT, "chunk.num_chunks");
  auto swapped = capture;
  std::swap(swapped[0], swapped[1]);
  expect_rejected(swapped, grpc::StatusCode::INVALID_ARGUMENT, "chunk.chunk_index");
  auto duplicated = capture;
  duplicated.insert(duplicated.begin() + 1, capture[0]);
  expect_rejected(duplicated, grpc::StatusCode::INVALID_ARGUMENT, "chunk.chunk_index");
  auto short_labels = capture;
  short_labels[1].mutable_chunk()->mutable_instance_ids()->resize(short_labels[1].chunk().instance_ids().size() - 4);
  expect_rejected(short_labels, grpc::StatusCode::INVALID_ARGUMENT, "chunk.instance_ids");
  auto nan_pose = capture;
  nan_pose[0].mutable_chunk()->mutable_sensor_pose()->mutable_position()->set_x(std::nan(""));
  expect_rejected(nan_pose, grpc::StatusCode::INVALID_ARGUMENT, "chunk.sensor_pose.position.x");
  // The key range ends at 1638.4 m (5 cm voxels): a sensor moved to x = 1638 with a point
  // 1 m in front of it.
  auto off_map = capture;
  const float beyond = 1639.0f;
  off_map[0].mutable_chunk()->mutable_sensor_pose()->mutable_position()->set_x(1638.0);
  std::memcpy(off_map[1].mutable_chunk()->mutable_xyz()->data(), &beyond, 4);
  expect_rejected(off_map, grpc::StatusCode::OUT_OF_RANGE, "chunk.xyz");
}

TEST_F(PlannerMapTest, AnExportedMapResumesIntoAnIdenticalSession) {
  LoadWorld("prof_office");
  CreateSession("robot");
  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &integrated).ok());
  v1::CreateSessionRequest resume;
  resume.set_session_id("resumed");
  resume.mutable_resume()->set_octree(Export("robot", v1::MAP_FORMAT_OT));
  resume.mutable_resume()->set_semantic_layer(Export("robot", v1::MAP_FORMAT_SEMANTIC_LAYER));
  v1::CreateSessionResponse created;
  ASSERT_TRUE(planner_stub_->CreateSession(Context().get(), resume, &created).ok());
  EXPECT_EQ(Stats("resumed").map_checksum(), Stats("robot").map_checksum());
  EXPECT_EQ(Stats("resumed").scans_integrated(), 1u);
  // A broken file creates no session.
  resume.set_session_id("broken");
  resume.mutable_resume()->set_octree("# Octomap OcTree file\ngarbage");
  const grpc::Status s = planner_stub_->CreateSession(Context().get(), resume, &created);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("resume.octree"), std::string::npos);
  v1::GetSessionStatsRequest stats;
  stats.set_session_id("broken");
  v1::SessionStats answer;
  EXPECT_EQ(planner_stub_->GetSessionStats(Context().get(), stats, &answer).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_FALSE(Export("robot", v1::MAP_FORMAT_BT).empty());
}

TEST_F(PlannerMapTest, SessionsIntegrateConcurrentlyAndEachEndsAsIfAlone) {
  LoadWorld("unit_room");
  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  for (const char* id : {"a", "b", "alone"}) CreateSession(id);
  v1::IntegrateScanResponse r;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "alone", capture, &r).ok());
  // Two threads on session a, one on b, at once: a gets 2 clouds + 1, b 3.
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  const auto feed = [&](const std::string& id, int times) {
    auto stub = v1::Planner::NewStub(client::MakeChannel(planner_->address()));
    for (int i = 0; i < times; ++i) {
      v1::IntegrateScanResponse response;
      if (!client::IntegrateCapture(*stub, id, capture, &response).ok()) ++failures;
    }
  };
  threads.emplace_back(feed, "a", 2);
  threads.emplace_back(feed, "a", 1);
  threads.emplace_back(feed, "b", 3);
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(Stats("a").scans_integrated(), 3u);
  EXPECT_EQ(Stats("a").map_checksum(), Stats("alone").map_checksum());
  EXPECT_EQ(Stats("b").map_checksum(), Stats("alone").map_checksum());
}

TEST_F(PlannerMapTest, QueryVoxelsAnswersWhatTheBtExportSaysWithoutAnUncertainBand) {
  LoadWorld("prof_office");
  CreateSession("robot");
  // An empty map knows nothing.
  v1::QueryVoxelsResponse answer;
  ASSERT_TRUE(Query("robot", PackKey(32768, 32768, 32768), &answer).ok());
  EXPECT_EQ(answer.states(), std::string(1, char(v1::VOXEL_STATE_UNKNOWN)));
  EXPECT_EQ(answer.unknown(), 1u);

  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &integrated).ok());
  v1::GetGroundTruthRequest truth_request;
  truth_request.set_resolution_m(0.05);
  truth_request.set_include_keys(true);
  v1::GetGroundTruthResponse truth;
  ASSERT_TRUE(sim_stub_->GetGroundTruth(Context().get(), truth_request, &truth).ok());
  // Every object's keys as the simulator packed them, then the voxel of the camera (the
  // rays leave it: free) and a corner of the key space (never seen: unknown).
  std::string keys;
  for (const v1::ObjectTruth& t : truth.objects()) keys += t.keys();
  const v1::Vec3& camera = capture.front().chunk().sensor_pose().position();
  const auto key_of = [](double v) { return static_cast<uint16_t>(std::floor(v / 0.05) + 32768); };
  keys += PackKey(key_of(camera.x()), key_of(camera.y()), key_of(camera.z()));
  keys += PackKey(0, 0, 0);
  const size_t n = keys.size() / 6;
  ASSERT_TRUE(Query("robot", keys, &answer).ok());
  ASSERT_EQ(answer.states().size(), n);
  EXPECT_EQ(answer.occupied() + answer.free() + answer.unknown(), n);
  EXPECT_GT(answer.occupied(), 1000u);   // the first view sees a good part of the office
  EXPECT_EQ(answer.states()[n - 2], char(v1::VOXEL_STATE_FREE));
  EXPECT_EQ(answer.states()[n - 1], char(v1::VOXEL_STATE_UNKNOWN));

  // The same states from the .bt export, read by OctoMap itself.
  const std::string bt = Export("robot", v1::MAP_FORMAT_BT);
  std::istringstream in(bt);
  octomap::OcTree tree(0.05);
  ASSERT_TRUE(tree.readBinary(in));
  uint64_t counts[3] = {0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const VoxelKey k = PackedKeyAt(keys, i);
    const octomap::OcTreeKey key(k.x, k.y, k.z);
    const octomap::OcTreeNode* node = tree.search(key);
    const int expected = node == nullptr          ? v1::VOXEL_STATE_UNKNOWN
                         : tree.isNodeOccupied(node) ? v1::VOXEL_STATE_OCCUPIED
                                                     : v1::VOXEL_STATE_FREE;
    ASSERT_EQ(int(answer.states()[i]), expected) << "key " << i;
    ++counts[expected];
  }
  EXPECT_EQ(answer.unknown(), counts[0]);
  EXPECT_EQ(answer.free(), counts[1]);
  EXPECT_EQ(answer.occupied(), counts[2]);

  // With an uncertain band (free only at p <= 0.3), the camera's voxel, passed by rays
  // once (p = 0.4), is neither free nor occupied: unknown, though a .bt export holds it
  // as a free leaf. Occupied voxels stay the same.
  v1::CreateSessionRequest banded;
  banded.set_session_id("banded");
  banded.mutable_sensor_model()->set_free_threshold(0.3);
  v1::CreateSessionResponse created;
  ASSERT_TRUE(planner_stub_->CreateSession(Context().get(), banded, &created).ok());
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "banded", capture, &integrated).ok());
  v1::QueryVoxelsResponse band_answer;
  ASSERT_TRUE(Query("banded", keys, &band_answer).ok());
  EXPECT_EQ(band_answer.states()[n - 2], char(v1::VOXEL_STATE_UNKNOWN));
  EXPECT_EQ(band_answer.occupied(), answer.occupied());

  // Bad requests name the field and change nothing.
  const uint64_t checksum = Stats("robot").map_checksum();
  grpc::Status s = Query("robot", keys.substr(0, 7), &answer);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("'keys'"), std::string::npos) << s.error_message();
  s = Query("nobody", keys, &answer);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("'session_id'"), std::string::npos) << s.error_message();
  s = Query("robot", std::string(6 * (4194304 + 1), '\0'), &answer);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.error_message().find("'keys'"), std::string::npos) << s.error_message();
  EXPECT_EQ(Stats("robot").map_checksum(), checksum);
}

}  // namespace
}  // namespace save
