// api.cloud_chunks_640x480: a 640x480 labelled cloud through the API's encoding
// (packed little-endian chunks of 1 MiB, serialised, parsed and joined by the planner's
// CloudAssembler) against what a protobuf user would write for it: one message with
// packed `repeated float` xyz and `repeated uint32` labels (bench/packed_cloud.proto),
// filled with Add(begin, end), serialised, parsed and copied out. Both on one thread.
#include <cmath>
#include <map>
#include <sstream>

#include "bench/bench_registry.h"
#include "packed_cloud.pb.h"  // generated from bench/packed_cloud.proto
#include "common/rpc/cloud_chunks.h"
#include "save/v1/planner.pb.h"
#include "server/api/cloud_assembler.h"

namespace save::bench {
namespace {

struct Cloud {
  std::vector<float> xyz;
  std::vector<uint32_t> ids;
};

/* A deterministic stand-in for one capture: a 640x480 grid of points on a wall 3 m
   away with a few objects' labels. */
Cloud MakeCloud() {
  Cloud cloud;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      cloud.xyz.push_back(3.0f);
      cloud.xyz.push_back(1.7f - u * 0.0054f);
      cloud.xyz.push_back(0.6f + 1.3f - v * 0.0054f);
      cloud.ids.push_back(static_cast<uint32_t>((u / 80 + v / 60) % 5));
    }
  }
  return cloud;
}

Cloud ThroughChunks(const Cloud& in, size_t* wire_bytes) {
  v1::Pose pose;
  pose.mutable_position()->set_z(0.6);
  // Every instance id a cloud names needs its class (the planner refuses nameless ones).
  const std::map<uint32_t, std::string> classes = {{1, "chair"}, {2, "desk"}, {3, "monitor"}, {4, "plant"}};
  auto chunks = rpc::SplitCloud("bench", pose, 1.0, in.xyz.data(), in.ids.data(), in.ids.size(), classes);
  planner::CloudAssembler assembler(in.ids.size());
  *wire_bytes = 0;
  v1::IntegrateScanRequest request;
  request.set_session_id("bench");
  for (auto& chunk : chunks) {
    request.mutable_chunk()->Swap(&chunk);   // as the client writes a capture's chunks
    const std::string wire = request.SerializeAsString();
    *wire_bytes += wire.size();
    v1::IntegrateScanRequest parsed;
    parsed.ParseFromString(wire);
    if (!assembler.Add(parsed).ok()) return {};
  }
  planner::LabelledCloud cloud;
  if (!assembler.Finish(&cloud).ok()) return {};
  return {std::move(cloud.xyz_W), std::move(cloud.instance_ids)};
}

Cloud ThroughPacked(const Cloud& in, size_t* wire_bytes) {
  PackedCloud message;
  message.mutable_xyz()->Add(in.xyz.begin(), in.xyz.end());
  message.mutable_labels()->Add(in.ids.begin(), in.ids.end());
  const std::string wire = message.SerializeAsString();
  *wire_bytes = wire.size();
  PackedCloud parsed;
  parsed.ParseFromString(wire);
  return {std::vector<float>(parsed.xyz().begin(), parsed.xyz().end()),
          std::vector<uint32_t>(parsed.labels().begin(), parsed.labels().end())};
}

BenchResult Run(const BenchOptions& options) {
  const Cloud input = MakeCloud();
  size_t ours_bytes = 0, baseline_bytes = 0;
  Cloud ours, baseline;
  BenchResult result;
  // The first run on its own: in a fresh process (save-bench runs this case first) it pays
  // for the pages the cloud's buffers touch first.
  const double first_ms = MedianMs({1, 0}, [&] { ours = ThroughChunks(input, &ours_bytes); });
  result.ours_ms = MedianMs(options, [&] { ours = ThroughChunks(input, &ours_bytes); });
  result.baseline_ms = MedianMs(options, [&] { baseline = ThroughPacked(input, &baseline_bytes); });
  result.agree = ours.xyz == input.xyz && ours.ids == input.ids && baseline.xyz == input.xyz &&
                 baseline.ids == input.ids;
  std::ostringstream detail;
  detail << input.ids.size() << " points; wire " << ours_bytes << " B (chunks) vs " << baseline_bytes
         << " B (one packed message); encode+parse+join; ours' first run " << first_ms << " ms";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("api.cloud_chunks_640x480", "a 640x480 labelled cloud: the API's 1 MiB chunks vs one packed protobuf message", Run);

}  // namespace save::bench
