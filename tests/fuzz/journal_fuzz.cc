// The data dir's files as a crash (or a disk) may leave them. The first byte picks what
// the rest is: 0, a journal file's bytes after its magic (framing and checksums as they
// are, so torn and corrupt tails are explored); 1, a snapshot's payload; 2, journal
// records' payloads (pieces, see fuzz_input.h) — past the checksums, which random bytes
// would rarely pass — each replayed into a session.
#include <string>

#include "server/store/record_file.h"
#include "server/store/session_codec.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

using namespace save::planner;

void ReplayAll(const std::vector<std::string_view>& records) {
  SessionConfig config;
  config.sensor_model.max_range_m = 3.0;   // rays of at most 60 voxels
  Session session("fuzz", "", config);
  std::lock_guard<std::mutex> lock(session.mutex());
  std::string error;
  for (const std::string_view bytes : records) {
    save::store::v1::Record record;
    if (!record.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) break;
    if (record.has_scan() && record.scan().instance_ids().size() > 4 * 20000) break;   // clouds kept small
    if (!Replay(record, &session, size_t{256} << 20, &error)) break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string error;
  switch (data[0] % 3) {
    case 0: {
      RecordFile::Contents contents;
      if (!RecordFile::Parse(std::string("SAVEJNL1").append(rest), "SAVEJNL1", &contents)) return 0;
      ReplayAll({contents.records.begin(), contents.records.end()});
      return 0;
    }
    case 1: {
      save::store::v1::Snapshot snapshot;
      if (!snapshot.ParseFromArray(rest.data(), static_cast<int>(rest.size()))) return 0;
      if (snapshot.octree().size() > (1 << 16)) return 0;   // maps kept small
      SessionOf(snapshot, size_t{256} << 20, &error);   // what a planner with 128 MiB sessions allows
      return 0;
    }
    default:
      ReplayAll(save::fuzz::Pieces(data + 1, size - 1, 16));
      return 0;
  }
}
