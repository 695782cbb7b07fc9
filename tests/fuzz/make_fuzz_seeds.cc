// Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/), made with the
// project's own writers: valid inputs of each decoder, small enough to mutate fast.
//   make_fuzz_seeds DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "common/rpc/cloud_chunks.h"
#include "server/map/octree_io.h"
#include "server/api/map_messages.h"
#include "server/store/record_file.h"
#include "server/store/session_codec.h"

namespace fs = std::filesystem;
using namespace save::planner;

namespace {

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/* A 2-byte length and the bytes: a piece of fuzz_input.h's Pieces(). */
std::string Piece(const std::string& bytes) {
  std::string out;
  out += static_cast<char>(bytes.size() & 0xFF);
  out += static_cast<char>((bytes.size() >> 8) & 0xFF);
  return out + bytes;
}

/* A small cloud: a wall of 60 points 1.5 m ahead, half of them on object 3. */
LabelledCloud SmallCloud() {
  LabelledCloud cloud;
  cloud.frame_id = "seed";
  cloud.p_WS = {0.0, 0.0, 0.6};
  for (int i = 0; i < 60; ++i) {
    cloud.xyz_W.insert(cloud.xyz_W.end(), {1.5f, 0.02f * (i % 10) - 0.1f, 0.1f * (i / 10)});
    cloud.instance_ids.push_back(i % 2 ? 3u : 0u);
  }
  cloud.classes[3] = "desk";
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_fuzz_seeds CORPUS_DIR WORLDS_DIR\n";
    return 2;
  }
  const fs::path root = argv[1], worlds = argv[2];
  const LabelledCloud cloud = SmallCloud();

  // IntegrateScan streams: the cloud in one chunk, and in three.
  for (const size_t per_chunk : {size_t{60}, size_t{20}}) {
    save::v1::Pose pose;
    pose.mutable_position()->set_z(0.6);
    const auto chunks = [&] {
      std::vector<save::v1::LabelledCloudChunk> out;
      const size_t n = cloud.size();
      for (size_t first = 0; first < n; first += per_chunk) {
        const size_t count = std::min(per_chunk, n - first);
        auto part = save::rpc::SplitCloud("seed", pose, 1.0, cloud.xyz_W.data() + 3 * first,
                                          cloud.instance_ids.data() + first, count, cloud.classes);
        save::v1::LabelledCloudChunk chunk = part.front();
        chunk.set_chunk_index(static_cast<uint32_t>(out.size()));
        chunk.set_num_chunks(static_cast<uint32_t>((n + per_chunk - 1) / per_chunk));
        out.push_back(chunk);
      }
      return out;
    }();
    std::string stream;
    for (const auto& chunk : chunks) {
      save::v1::IntegrateScanRequest request;
      request.set_session_id("robot");
      request.set_scan_id("scan-1");
      *request.mutable_chunk() = chunk;
      stream += Piece(request.SerializeAsString());
    }
    Write(root / "cloud_chunks_fuzz", "chunks-" + std::to_string(chunks.size()), stream);
  }

  // A map of that cloud, as .bt, .ot and semantic layer.
  SemanticMap map(0.05, SensorModel{}, NavGridConfig{});
  IntegrationResult result;
  std::string error;
  size_t bad = 0;
  if (!map.Integrate(cloud, &result, &error, &bad)) {
    std::cerr << "make_fuzz_seeds: " << error << "\n";
    return 1;
  }
  Write(root / "octree_import_fuzz", "map.ot", ExportOctree(map, OctreeFormat::kFull));
  Write(root / "octree_import_fuzz", "map.bt", ExportOctree(map, OctreeFormat::kBinary));
  Write(root / "octree_import_fuzz", "empty.ot",
        ExportOctree(SemanticMap(0.05, SensorModel{}, NavGridConfig{}), OctreeFormat::kFull));
  Write(root / "semantic_layer_fuzz", "layer", ToSemanticLayer(map).SerializeAsString());

  // World and ontology files: the repository's own (a world must be named as its file).
  for (const std::string world : {"unit_room", "prof_office"}) {
    std::string text = ReadText(worlds / (world + ".yaml"));
    const size_t at = text.find("name: " + world);
    if (at != std::string::npos) text.replace(at, 6 + world.size(), "name: fuzz");
    Write(root / "world_yaml_fuzz", world + ".yaml", text);
  }
  Write(root / "ontology_yaml_fuzz", "typical_sizes.yaml", ReadText(worlds / ".." / "ontology" / "typical_sizes.yaml"));

  // Config and token files.
  Write(root / "config_yaml_fuzz", "planner.yaml",
        "log_level: info\nserver:\n  listen: 127.0.0.1:50051\n  workers: 4\n  max_queued_calls: 256\n"
        "  stream_idle_timeout_s: 30\n  max_message_mib: 64\n  shutdown_grace_s: 5\n  compute_threads: 0\n"
        "  tls_cert: c.pem\n  tls_key: k.pem\n  tls_client_ca: ca.pem\n  tokens: t.yaml\n  allow_insecure: false\n"
        "planner:\n  max_sessions: 16\n  max_scan_points: 2000000\n  max_session_memory_mib: 1024\n"
        "  max_memory_mib: 8192\n  data_dir: /var/lib/save\n  fsync: true\n  snapshot_every: 200\n");
  Write(root / "config_yaml_fuzz", "sim.yaml", "server:\n  listen: 0.0.0.0:50052\nsimulator:\n  worlds_dir: /w\n");
  Write(root / "config_yaml_fuzz", "tokens.yaml",
        "tokens:\n  - principal: robot-1\n    token: 0123456789abcdef0123\n  - principal: lab@example\n"
        "    token: fedcba9876543210fedc\n");

  // A journal (a scan, a decision, an outcome) and a snapshot, after the byte that tells
  // journal_fuzz what follows: 0 a journal file (after its magic), 1 a snapshot's
  // payload, 2 records' payloads as pieces.
  const auto frame = [](const std::string& payload) {
    std::string header(8, '\0');
    const uint32_t length = static_cast<uint32_t>(payload.size()), crc = Crc32c(payload);
    for (int i = 0; i < 4; ++i) {
      header[i] = static_cast<char>((length >> (8 * i)) & 0xFF);
      header[4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
    }
    return header + payload;
  };
  DecisionCommit commit;
  DecisionRecord open;
  open.target_id = 3;
  open.goal = {1.0, 0.5, 0.3};
  commit.exploration.decisions[1] = open;
  commit.exploration.next_decision_id = 2;
  commit.exploration.objects[3].views_failed = 1;
  commit.request_id = "decision-0";
  commit.answer = "answer";
  OutcomeReport report;
  report.decision_id = 1;
  report.kind = OutcomeReport::Kind::kCollision;
  report.final_pose = {0.5, 0.2, 0.3};
  const std::string records[] = {RecordOfScan("scan-1", cloud).SerializeAsString(),
                                 RecordOfDecision(commit).SerializeAsString(),
                                 RecordOfOutcome(report).SerializeAsString()};
  std::string journal(1, '\0'), pieces(1, '\2');
  for (const std::string& r : records) {
    journal += frame(r);
    pieces += Piece(r);
  }
  Write(root / "journal_fuzz", "journal", journal);
  Write(root / "journal_fuzz", "records", pieces);
  Session session("robot", "alice", SessionConfig{});
  {
    std::lock_guard<std::mutex> lock(session.mutex());
    session.IntegrateScan(cloud, "scan-1", ~size_t{0});
    Write(root / "journal_fuzz", "snapshot", std::string(1, '\1') + SnapshotOf(session).SerializeAsString());
  }
  std::cout << "seeds written to " << root << "\n";
  return 0;
}
