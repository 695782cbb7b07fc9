// api.cloud_chunks_640x480: a 640x480 labelled cloud through the API's encoding
// (packed little-endian chunks of 1 MiB, serialised, parsed and joined by the planner's
// CloudAssembler) against protobuf's one-message-per-point encoding of the same points.
#include <cmath>
#include <map>
#include <sstream>

#include "bench/bench_registry.h"
#include "per_point_cloud.pb.h"  // generated from bench/per_point_cloud.proto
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
  const auto chunks = rpc::SplitCloud("bench", pose, 1.0, in.xyz.data(), in.ids.data(), in.ids.size(), classes);
  planner::CloudAssembler assembler(in.ids.size());
  *wire_bytes = 0;
  for (const auto& chunk : chunks) {
    v1::IntegrateScanRequest request;
    request.set_session_id("bench");
    *request.mutable_chunk() = chunk;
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

Cloud ThroughPerPoint(const Cloud& in, size_t* wire_bytes) {
  PerPointCloud message;
  for (size_t i = 0; i < in.ids.size(); ++i) {
    PerPoint* p = message.add_points();
    p->set_x(in.xyz[3 * i]);
    p->set_y(in.xyz[3 * i + 1]);
    p->set_z(in.xyz[3 * i + 2]);
    p->set_label(in.ids[i]);
  }
  const std::string wire = message.SerializeAsString();
  *wire_bytes = wire.size();
  PerPointCloud parsed;
  parsed.ParseFromString(wire);
  Cloud out;
  out.xyz.reserve(3 * parsed.points_size());
  for (const PerPoint& p : parsed.points()) {
    out.xyz.insert(out.xyz.end(), {p.x(), p.y(), p.z()});
    out.ids.push_back(p.label());
  }
  return out;
}

BenchResult Run(const BenchOptions& options) {
  const Cloud input = MakeCloud();
  size_t ours_bytes = 0, baseline_bytes = 0;
  Cloud ours, baseline;
  BenchResult result;
  result.ours_ms = MedianMs(options.repeats, [&] { ours = ThroughChunks(input, &ours_bytes); });
  result.baseline_ms = MedianMs(options.repeats, [&] { baseline = ThroughPerPoint(input, &baseline_bytes); });
  result.agree = ours.xyz == input.xyz && ours.ids == input.ids && baseline.xyz == input.xyz &&
                 baseline.ids == input.ids;
  std::ostringstream detail;
  detail << input.ids.size() << " points; wire " << ours_bytes << " B (chunks) vs " << baseline_bytes
         << " B (per point); encode+parse+join";
  result.detail = detail.str();
  return result;
}

}  // namespace

SAVE_BENCHMARK("api.cloud_chunks_640x480", "a 640x480 labelled cloud: packed 1 MiB chunks vs per-point messages", Run);

}  // namespace save::bench
