#include "server/api/cloud_assembler.h"

#include <gtest/gtest.h>

#include "common/rpc/cloud_chunks.h"

namespace save::planner {
namespace {

std::vector<v1::IntegrateScanRequest> MakeStream(size_t points, const std::string& session = "s1") {
  std::vector<float> xyz(3 * points, 1.0f);
  std::vector<uint32_t> ids(points, 2);
  v1::Pose pose;
  pose.mutable_position()->set_z(0.6);
  std::vector<v1::IntegrateScanRequest> stream;
  for (auto& chunk : rpc::SplitCloud("frame-7", pose, 3.0, xyz.data(), ids.data(), points, {{2, "chair"}})) {
    v1::IntegrateScanRequest request;
    request.set_session_id(session);
    *request.mutable_chunk() = chunk;
    stream.push_back(request);
  }
  return stream;
}

grpc::Status Feed(CloudAssembler& assembler, const std::vector<v1::IntegrateScanRequest>& stream) {
  for (const auto& request : stream) {
    const grpc::Status status = assembler.Add(request);
    if (!status.ok()) return status;
  }
  LabelledCloud cloud;
  return assembler.Finish(&cloud);
}

TEST(CloudAssemblerTest, TheFirstChunkAnnouncesItsPointsTimesTheChunksAtMostTheLimit) {
  // Three chunks, the first full: 3 x 65,536 announced for 2 x 65,536 + 10 sent.
  const auto stream = MakeStream(2 * rpc::kPointsPerChunk + 10);
  ASSERT_EQ(stream.size(), 3u);
  CloudAssembler assembler(1'000'000);
  EXPECT_EQ(assembler.announced_points(), 0u);
  ASSERT_TRUE(assembler.Add(stream[0]).ok());
  EXPECT_EQ(assembler.announced_points(), 3 * rpc::kPointsPerChunk);
  assembler.ReserveAnnounced();   // the chunks then land in place, the cloud the same
  for (size_t i = 1; i < stream.size(); ++i) ASSERT_TRUE(assembler.Add(stream[i]).ok());
  LabelledCloud cloud;
  ASSERT_TRUE(assembler.Finish(&cloud).ok());
  EXPECT_EQ(cloud.size(), 2 * rpc::kPointsPerChunk + 10);
  EXPECT_GE(cloud.xyz_W.capacity(), 3 * 3 * rpc::kPointsPerChunk);
  // A limit below the announcement caps it.
  CloudAssembler small(150'000);
  ASSERT_TRUE(small.Add(stream[0]).ok());
  EXPECT_EQ(small.announced_points(), 150'000u);
}

TEST(CloudAssemblerTest, JoinsChunksInOrder) {
  const auto stream = MakeStream(rpc::kPointsPerChunk + 10);
  ASSERT_EQ(stream.size(), 2u);
  CloudAssembler assembler(1'000'000);
  for (const auto& request : stream) ASSERT_TRUE(assembler.Add(request).ok());
  LabelledCloud cloud;
  ASSERT_TRUE(assembler.Finish(&cloud).ok());
  EXPECT_EQ(cloud.size(), rpc::kPointsPerChunk + 10);
  EXPECT_EQ(cloud.frame_id, "frame-7");
  EXPECT_EQ(cloud.p_WS.z(), 0.6);
  EXPECT_EQ(cloud.sim_time_s, 3.0);
  EXPECT_EQ(cloud.classes.at(2), "chair");
  EXPECT_EQ(cloud.instance_ids.back(), 2u);
}

TEST(CloudAssemblerTest, RejectsOutOfOrderDuplicatedAndMissingChunks) {
  auto stream = MakeStream(2 * rpc::kPointsPerChunk + 1);  // 3 chunks
  {
    CloudAssembler a(1'000'000);
    EXPECT_EQ(Feed(a, {stream[0], stream[2]}).error_message(),
              "field 'chunk.chunk_index': expected 1, got 2 (out of order or missing)");
  }
  {
    CloudAssembler a(1'000'000);
    EXPECT_EQ(Feed(a, {stream[0], stream[0]}).error_message(),
              "field 'chunk.chunk_index': expected 1, got 0 (duplicated)");
  }
  {
    CloudAssembler a(1'000'000);
    EXPECT_EQ(Feed(a, {stream[0], stream[1]}).error_message(),
              "field 'chunk.num_chunks': the stream ended after 2 of 3 chunks");
  }
  {
    CloudAssembler a(1'000'000);
    EXPECT_EQ(Feed(a, {}).error_message(), "field 'chunk': the stream carried no chunk");
  }
}

TEST(CloudAssemblerTest, RejectsMalformedPayloads) {
  auto stream = MakeStream(10);
  {
    auto bad = stream;
    bad[0].mutable_chunk()->mutable_instance_ids()->resize(36);
    CloudAssembler a(100);
    const grpc::Status s = Feed(a, bad);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(s.error_message(),
              "field 'chunk.instance_ids': must hold 4 bytes per point: 10 points need 40 bytes, got 36");
  }
  {
    auto bad = stream;
    bad[0].mutable_chunk()->mutable_xyz()->resize(119);
    CloudAssembler a(100);
    EXPECT_NE(Feed(a, bad).error_message().find("multiple of 12"), std::string::npos);
  }
  {
    auto bad = stream;
    bad[0].mutable_chunk()->clear_sensor_pose();
    CloudAssembler a(100);
    EXPECT_EQ(Feed(a, bad).error_message(), "field 'chunk.sensor_pose': is required");
  }
  {
    auto bad = stream;
    bad[0].mutable_chunk()->mutable_sensor_pose()->mutable_orientation()->set_w(2.0);
    CloudAssembler a(100);
    EXPECT_NE(Feed(a, bad).error_message().find("chunk.sensor_pose.orientation"), std::string::npos);
  }
  {
    CloudAssembler a(5);  // the cloud has 10 points
    EXPECT_EQ(Feed(a, stream).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  {
    auto bad = stream;
    bad[0].mutable_chunk()->mutable_xyz()->resize((1 << 20) + 12);
    CloudAssembler a(1'000'000);
    EXPECT_EQ(Feed(a, bad).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
}

TEST(CloudAssemblerTest, RejectsAStreamThatChangesSessionOrFrame) {
  auto stream = MakeStream(rpc::kPointsPerChunk + 1);
  stream[1].set_session_id("other");
  CloudAssembler a(1'000'000);
  EXPECT_EQ(Feed(a, stream).error_message(), "field 'session_id': changed within the stream ('s1', then 'other')");
  auto frames = MakeStream(rpc::kPointsPerChunk + 1);
  frames[1].mutable_chunk()->set_frame_id("x");
  CloudAssembler b(1'000'000);
  EXPECT_NE(Feed(b, frames).error_message().find("chunk.frame_id"), std::string::npos);
}

}  // namespace
}  // namespace save::planner
