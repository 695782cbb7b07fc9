// IntegrateScan's decoder: chunks as a client sends them (a sequence of serialized
// IntegrateScanRequest), through CloudAssembler, and a cloud it accepts into a map.
#include <string>

#include "server/session/session.h"
#include "server/api/cloud_assembler.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace save::planner;
  CloudAssembler assembler(20000);   // a small cloud limit keeps each run short
  for (const std::string_view piece : save::fuzz::Pieces(data, size, 8)) {
    save::v1::IntegrateScanRequest request;
    if (!request.ParseFromArray(piece.data(), static_cast<int>(piece.size()))) return 0;
    if (!assembler.Add(request).ok()) return 0;
  }
  LabelledCloud cloud;
  if (!assembler.Finish(&cloud).ok()) return 0;
  SessionConfig config;
  config.sensor_model.max_range_m = 3.0;   // rays of at most 60 voxels
  Session session("fuzz", "", config);
  std::lock_guard<std::mutex> lock(session.mutex());
  session.IntegrateScan(cloud, assembler.scan_id(), ~size_t{0});
  session.map().Checksum();
  return 0;
}
