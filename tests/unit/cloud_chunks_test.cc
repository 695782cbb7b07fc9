#include "common/rpc/cloud_chunks.h"

#include <cstring>

#include <gtest/gtest.h>

namespace save::rpc {
namespace {

TEST(CloudChunksTest, SplitsIntoOneMebibyteChunksInOrder) {
  const size_t n = 2 * kPointsPerChunk + 5;
  std::vector<float> xyz(3 * n);
  std::vector<uint32_t> ids(n);
  for (size_t i = 0; i < n; ++i) {
    xyz[3 * i] = static_cast<float>(i);
    ids[i] = static_cast<uint32_t>(i % 7);
  }
  v1::Pose pose;
  pose.mutable_position()->set_x(1.0);
  const auto chunks = SplitCloud("f", pose, 2.5, xyz.data(), ids.data(), n, {{3, "desk"}});
  ASSERT_EQ(chunks.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(chunks[c].chunk_index(), c);
    EXPECT_EQ(chunks[c].num_chunks(), 3u);
    EXPECT_LE(chunks[c].xyz().size() + chunks[c].instance_ids().size(), size_t{1} << 20);
  }
  EXPECT_EQ(chunks[2].xyz().size(), 12u * 5);
  EXPECT_TRUE(chunks[0].has_sensor_pose());
  EXPECT_EQ(chunks[0].sim_time_s(), 2.5);
  EXPECT_EQ(chunks[0].instance_classes().at(3), "desk");
  float first_of_last;
  std::memcpy(&first_of_last, chunks[2].xyz().data(), 4);
  EXPECT_EQ(first_of_last, static_cast<float>(2 * kPointsPerChunk));
}

TEST(CloudChunksTest, AnEmptyCloudIsOneEmptyChunk) {
  const auto chunks = SplitCloud("f", v1::Pose(), 0.0, nullptr, nullptr, 0, {});
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].num_chunks(), 1u);
  EXPECT_TRUE(chunks[0].xyz().empty());
}

}  // namespace
}  // namespace save::rpc
