// The planner's data dir: the record framing (CRC-32C, torn tails), and sessions restored
// from snapshots and journals that are the sessions that were written — down to the
// decisions they make next.
#include "server/store/data_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "server/map/voxel_store.h"
#include "server/nbv/next_best_view.h"
#include "server/ontology/ontology.h"
#include "server/store/record_file.h"
#include "server/store/session_codec.h"
#include "tests/support/sim_capture.h"

namespace save::planner {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/data_dir_test_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(RecordFileTest, Crc32cMatchesTheStandardCheckValueAndABitwiseReference) {
  EXPECT_EQ(Crc32c("123456789"), 0xE3069283u);   // the CRC-32C catalogue's check value
  EXPECT_EQ(Crc32c(""), 0u);
  // Every length around the 8-byte steps of the crc32 instruction, and chaining.
  const auto reference = [](std::string_view bytes) {
    uint32_t crc = ~0u;
    for (const char c : bytes) {
      crc ^= static_cast<uint8_t>(c);
      for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
    }
    return ~crc;
  };
  std::string bytes;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(Crc32c(bytes), reference(bytes)) << i;
    EXPECT_EQ(Crc32c(std::string_view(bytes).substr(i / 2), Crc32c(std::string_view(bytes).substr(0, i / 2))),
              reference(bytes))
        << i;
    bytes += static_cast<char>(i * 37 + 11);
  }
}

TEST(RecordFileTest, AppendedRecordsAreInTheFileAndATornTailIsCutWhereverItFalls) {
  const std::string path = TempDir("records") + "/journal";
  RecordFile file;
  std::string error;
  ASSERT_TRUE(file.Create(path, "TESTJNL1", true, &error)) << error;
  std::vector<std::string> payloads = {"one", std::string(1000, 'x'), "", "three", "four"};
  std::vector<uint64_t> ends;
  for (const std::string& p : payloads) {
    ASSERT_TRUE(file.Append(p, &error)) << error;
    ends.push_back(file.size());
    // Acknowledged means in the file: another reader sees it at once.
    RecordFile::Contents now;
    ASSERT_TRUE(RecordFile::Read(path, "TESTJNL1", &now, &error));
    EXPECT_EQ(now.records.back(), p);
  }
  file.Close();
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string whole = bytes.str();
  // Cut anywhere: the whole records before the cut, nothing of the one it splits.
  for (uint64_t cut = 8; cut <= whole.size(); ++cut) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << whole.substr(0, cut);
    RecordFile::Contents contents;
    ASSERT_TRUE(RecordFile::Read(path, "TESTJNL1", &contents, &error));
    size_t whole_records = 0;
    while (whole_records < ends.size() && ends[whole_records] <= cut) ++whole_records;
    ASSERT_EQ(contents.records.size(), whole_records) << cut;
    EXPECT_EQ(contents.valid_bytes, whole_records == 0 ? 8 : ends[whole_records - 1]) << cut;
    EXPECT_EQ(contents.tail_problem.empty(), contents.valid_bytes == cut) << cut;
  }
  // A flipped byte in the fourth record's payload: three stand, the rest is a bad tail.
  std::string corrupt = whole;
  corrupt[ends[3] - 1] ^= 0x40;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << corrupt;
  RecordFile::Contents contents;
  ASSERT_TRUE(RecordFile::Read(path, "TESTJNL1", &contents, &error));
  EXPECT_EQ(contents.records.size(), 3u);
  EXPECT_NE(contents.tail_problem.find("checksum"), std::string::npos) << contents.tail_problem;
  // Another kind of file is refused, not read as records.
  EXPECT_FALSE(RecordFile::Read(path, "OTHERMG1", &contents, &error));
}

// Found by the journal fuzzer: a scan record without points copied zero bytes from a null
// pointer (undefined behaviour, reported by the sanitizer presets).
TEST(SessionCodecTest, AScanRecordWithoutPointsReplaysAsAnEmptyCloud) {
  LabelledCloud empty;
  empty.p_WS = {0.0, 0.0, 0.6};
  const store::v1::Record record = RecordOfScan("scan-0", empty);
  const LabelledCloud back = CloudOf(record.scan());
  EXPECT_EQ(back.size(), 0u);
  EXPECT_EQ(back.p_WS, empty.p_WS);
  Session session("s", "", SessionConfig{});
  std::lock_guard<std::mutex> lock(session.mutex());
  std::string error;
  EXPECT_TRUE(Replay(record, &session, ~size_t{0}, &error)) << error;
  EXPECT_EQ(session.counters().scans_integrated, 1u);
}

/* Drives a session through prof_office as an episode does: captures, decisions, motions,
   outcomes, every change through the Session (and so through its log). */
class Episode {
 public:
  /* `scans_before`: scan ids the session has seen already (a restored one). */
  explicit Episode(Session* session, int scans_before = 0) : session_(session), scans_(scans_before) {
    std::string error;
    EXPECT_TRUE(sim_.LoadWorld(sim::LoadWorldFile(std::string(SAVE_WORLDS_DIR) + "/prof_office.yaml"), &error));
    ontology_ = Ontology::Load(SAVE_ONTOLOGY_FILE);
  }
  void Capture() {
    std::lock_guard<std::mutex> lock(session_->mutex());
    const auto answer = session_->IntegrateScan(testing::CloudOfCapture(sim_, sim_.Capture(false)),
                                                "scan-" + std::to_string(++scans_), ~size_t{0});
    EXPECT_EQ(answer.status, Session::ScanAnswer::Status::kIntegrated) << answer.error;
  }
  /* The decision from the robot's pose, on a copy of the state (nothing kept). */
  static NbvDecision Decide(Session* session, const Ontology& ontology, const Pose2D& pose, ExplorationState* state) {
    NbvRequest request;
    request.robot = pose;
    request.strategy = FindStrategy("s-ave");
    request.parameters.gain_rays_h = 80;
    request.parameters.gain_rays_v = 60;
    request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    *state = session->exploration();
    return DecideNextBestView(session->map(), session->config(), session->counters(), ontology, state, request);
  }
  /* One step: decide, keep it, drive there integrating the captures, report. False when done. */
  bool Step() {
    DecisionCommit commit;
    NbvDecision decision;
    {
      std::lock_guard<std::mutex> lock(session_->mutex());
      decision = Decide(session_, ontology_, sim_.pose(), &commit.exploration);
      if (decision.done) return false;
      commit.request_id = "decision-" + std::to_string(++decisions_);
      commit.answer = "answer " + std::to_string(decisions_);
      std::string error;
      EXPECT_TRUE(session_->CommitDecision(std::move(commit), &error)) << error;
    }
    sim::PathOptions options;
    options.pose_rate_hz = 0;
    std::vector<Pose2D> captures;
    const sim::MotionReport motion = sim_.ExecutePath(decision.path, options, [&](const sim::MotionEvent& e) {
      if (e.kind == sim::MotionEvent::Kind::kCapture) {
        std::lock_guard<std::mutex> lock(session_->mutex());
        session_->IntegrateScan(testing::CloudOfCapture(sim_, *e.capture), "scan-" + std::to_string(++scans_), ~size_t{0});
      }
      return true;
    });
    OutcomeReport report;
    report.decision_id = decision.decision_id;
    report.kind = motion.end == sim::MotionEnd::kReached ? OutcomeReport::Kind::kReached
                : motion.end == sim::MotionEnd::kCollision ? OutcomeReport::Kind::kCollision
                                                           : OutcomeReport::Kind::kFailed;
    report.final_pose = motion.final_pose;
    report.travelled_m = motion.travelled_m;
    report.sim_time_s = motion.sim_time_s;
    std::lock_guard<std::mutex> lock(session_->mutex());
    std::string error;
    EXPECT_EQ(session_->ReportOutcome(report, &error), Session::OutcomeStatus::kRecorded);
    return true;
  }
  const Ontology& ontology() const { return ontology_; }
  Pose2D pose() const { return sim_.pose(); }

 private:
  Session* session_;
  sim::Simulator sim_;
  Ontology ontology_;
  int scans_ = 0, decisions_ = 0;
};

/* Everything observable of a session must be the same. */
void ExpectSameSession(Session& a, Session& b, const Ontology& ontology, const Pose2D& pose) {
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(a.owner(), b.owner());
  EXPECT_EQ(a.map().Checksum(), b.map().Checksum());
  // Field by field, so a difference says where it is (the whole is megabytes).
  const store::v1::Snapshot sa_ = SnapshotOf(a), sb_ = SnapshotOf(b);
  const auto* descriptor = store::v1::Snapshot::descriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    store::v1::Snapshot fa, fb;
    fa.CopyFrom(sa_);
    fb.CopyFrom(sb_);
    for (int j = 0; j < descriptor->field_count(); ++j) {
      if (j == i) continue;
      fa.GetReflection()->ClearField(&fa, descriptor->field(j));
      fb.GetReflection()->ClearField(&fb, descriptor->field(j));
    }
    EXPECT_TRUE(fa.SerializeAsString() == fb.SerializeAsString()) << "snapshot field " << descriptor->field(i)->name();
  }
  // What the snapshot does not hold but rebuilds: the navigation grid and the frontiers.
  std::vector<std::tuple<uint16_t, uint16_t, int, bool>> cells_a, cells_b;
  a.map().nav_grid().ForEachKnown([&](uint16_t x, uint16_t y, CellState s) {
    cells_a.emplace_back(x, y, static_cast<int>(s), a.map().nav_grid().Blocked(x, y));
  });
  b.map().nav_grid().ForEachKnown([&](uint16_t x, uint16_t y, CellState s) {
    cells_b.emplace_back(x, y, static_cast<int>(s), b.map().nav_grid().Blocked(x, y));
  });
  std::sort(cells_a.begin(), cells_a.end());
  std::sort(cells_b.begin(), cells_b.end());
  EXPECT_EQ(cells_a, cells_b);
  EXPECT_EQ(a.map().frontiers().cells(), b.map().frontiers().cells());
  // And the decision each makes next.
  ExplorationState sa, sb;
  const NbvDecision da = Episode::Decide(&a, ontology, pose, &sa);
  const NbvDecision db = Episode::Decide(&b, ontology, pose, &sb);
  EXPECT_EQ(da.done, db.done);
  EXPECT_EQ(da.decision_id, db.decision_id);
  EXPECT_EQ(da.target_id, db.target_id);
  ASSERT_EQ(da.path.size(), db.path.size());
  for (size_t i = 0; i < da.path.size(); ++i) {
    EXPECT_EQ(da.path[i].x, db.path[i].x);
    EXPECT_EQ(da.path[i].y, db.path[i].y);
  }
  ASSERT_EQ(da.candidates.size(), db.candidates.size());
  for (size_t i = 0; i < da.candidates.size(); ++i) EXPECT_EQ(da.candidates[i].gain, db.candidates[i].gain);
  EXPECT_EQ(ToRecord(sa).SerializeAsString(), ToRecord(sb).SerializeAsString());
}

TEST(DataDirTest, ARestoredSessionIsTheSessionThatWasWrittenAndDecidesAlike) {
  DataDir::Options options;
  options.path = TempDir("restore");
  options.snapshot_every = 40;   // several generations within the episode
  DataDir dir(options);
  std::string error;
  ASSERT_TRUE(dir.Open(&error)) << error;
  auto live = std::make_shared<Session>("robot", "alice", SessionConfig{});
  ASSERT_TRUE(dir.AddSession(live.get(), &error)) << error;
  Episode episode(live.get());
  episode.Capture();
  for (int step = 0; step < 4 && episode.Step(); ++step) {}

  DataDir reopened(options);
  ASSERT_TRUE(reopened.Open(&error));
  std::vector<std::shared_ptr<Session>> restored;
  const DataDir::RestoreReport report = reopened.Restore(&restored);
  ASSERT_EQ(restored.size(), 1u);
  EXPECT_EQ(report.torn_tails, 0u);
  EXPECT_GT(report.records, 0u);   // a journal was replayed on top of the latest snapshot
  // Old generations are gone: one snapshot, one journal.
  size_t files = 0;
  for (const auto& f : fs::directory_iterator(options.path + "/sessions/session-robot")) files += f.is_regular_file();
  EXPECT_EQ(files, 2u);
  std::lock_guard<std::mutex> a(live->mutex());
  std::lock_guard<std::mutex> b(restored[0]->mutex());
  ExpectSameSession(*live, *restored[0], episode.ontology(), episode.pose());
}

TEST(DataDirTest, ATornJournalTailIsDroppedAndTheJournalGoesOnAfterTheLastWholeRecord) {
  DataDir::Options options;
  options.path = TempDir("torn");
  options.snapshot_every = 1000;
  std::string error;
  std::string journal;
  {
    DataDir dir(options);
    ASSERT_TRUE(dir.Open(&error));
    auto session = std::make_shared<Session>("robot", "", SessionConfig{});
    ASSERT_TRUE(dir.AddSession(session.get(), &error)) << error;
    Episode episode(session.get());
    episode.Capture();
    episode.Capture();
    journal = options.path + "/sessions/session-robot/journal-0";
  }
  // A crash in the middle of the second record's write.
  const uint64_t size = fs::file_size(journal);
  fs::resize_file(journal, size - 1000);
  std::vector<std::shared_ptr<Session>> restored;
  {
    DataDir dir(options);
    ASSERT_TRUE(dir.Open(&error));
    const auto report = dir.Restore(&restored);
    ASSERT_EQ(restored.size(), 1u);
    EXPECT_EQ(report.torn_tails, 1u);
    EXPECT_EQ(report.records, 1u);
    EXPECT_EQ(restored[0]->counters().scans_integrated, 1u);
    // The next change follows the last whole record...
    Episode episode(restored[0].get(), 2);
    episode.Capture();
    EXPECT_EQ(restored[0]->counters().scans_integrated, 2u);
  }
  // ... so the journal reads cleanly to the end again.
  restored.clear();
  DataDir again(options);
  ASSERT_TRUE(again.Open(&error));
  const auto report = again.Restore(&restored);
  EXPECT_EQ(report.torn_tails, 0u);
  EXPECT_EQ(report.records, 2u);
  ASSERT_EQ(restored.size(), 1u);
  EXPECT_EQ(restored[0]->counters().scans_integrated, 2u);
}

/* What a data dir reopened on `options` with `max_map_bytes` restored: its report, the
   sessions and the first one's scans. The sessions are dropped before the data dir, whose
   options their journals refer to. */
struct Restored {
  DataDir::RestoreReport report;
  size_t sessions = 0;
  uint64_t scans = 0;
};
Restored RestoreWithLimit(DataDir::Options options, size_t max_map_bytes) {
  options.max_map_bytes = max_map_bytes;
  DataDir dir(options);
  std::string error;
  EXPECT_TRUE(dir.Open(&error)) << error;
  std::vector<std::shared_ptr<Session>> sessions;
  Restored out;
  out.report = dir.Restore(&sessions);
  out.sessions = sessions.size();
  if (!sessions.empty()) out.scans = sessions[0]->counters().scans_integrated;
  return out;
}

/* Whether the data dir at `path` set session `id` aside as unreadable. */
bool SetAside(const std::string& path, const std::string& id) {
  for (const auto& f : fs::directory_iterator(path)) {
    if (f.path().filename().string().rfind("unreadable-session-" + id, 0) == 0) return true;
  }
  return false;
}

TEST(DataDirTest, ARemovedSessionStaysRemovedAndAnUnreadableOneIsSetAside) {
  DataDir::Options options;
  options.path = TempDir("remove");
  std::string error;
  {
    DataDir dir(options);
    ASSERT_TRUE(dir.Open(&error));
    auto gone = std::make_shared<Session>("gone", "", SessionConfig{});
    auto kept = std::make_shared<Session>("..", "", SessionConfig{});   // a valid id that is no path
    auto broken = std::make_shared<Session>("broken", "", SessionConfig{});
    ASSERT_TRUE(dir.AddSession(gone.get(), &error)) << error;
    ASSERT_TRUE(dir.AddSession(kept.get(), &error)) << error;
    ASSERT_TRUE(dir.AddSession(broken.get(), &error)) << error;
    ASSERT_TRUE(dir.RemoveSession(gone.get(), &error)) << error;
  }
  std::ofstream(options.path + "/sessions/session-broken/snapshot-0", std::ios::trunc) << "SAVESNP1garbage";
  DataDir dir(options);
  ASSERT_TRUE(dir.Open(&error));
  std::vector<std::shared_ptr<Session>> restored;
  const auto report = dir.Restore(&restored);
  ASSERT_EQ(restored.size(), 1u);
  EXPECT_EQ(restored[0]->id(), "..");
  EXPECT_EQ(report.unreadable, 1u);
  EXPECT_FALSE(fs::exists(options.path + "/sessions/session-broken"));
  EXPECT_TRUE(SetAside(options.path, "broken"));
}

/* A snapshot's map is bounded by the bytes its voxel blocks would take, not trusted for
   being the planner's own (a 4.6 KiB snapshot payload, found by the fuzzer, named 8 GiB
   of them): by the caller's limit and one cloud more (OneCloudBlockBytes: 1 MiB at a
   0.5 m range, 55 MiB at the default 5 m). One capture's map (1.7 MB of blocks) under
   0.5 m settings is refused at a 256 KiB limit with a message that says so, and under
   its own 5 m settings passes it; a data dir whose limit the snapshot passes sets the
   session aside. */
TEST(DataDirTest, ASnapshotWhoseMapWouldPassTheLimitIsRefusedAndSetAside) {
  DataDir::Options options;
  options.path = TempDir("map_limit");
  options.snapshot_every = 1;   // the capture's map in a snapshot, not only in the journal
  std::string error;
  size_t map_bytes = 0;
  store::v1::Snapshot short_range;
  {
    DataDir dir(options);
    ASSERT_TRUE(dir.Open(&error)) << error;
    auto session = std::make_shared<Session>("robot", "", SessionConfig{});
    ASSERT_TRUE(dir.AddSession(session.get(), &error)) << error;
    Episode episode(session.get());
    episode.Capture();
    std::lock_guard<std::mutex> lock(session->mutex());
    map_bytes = session->map().store().memory_bytes();   // the voxel blocks alone
    const store::v1::Snapshot snapshot = SnapshotOf(*session);
    short_range = snapshot;
    short_range.mutable_config()->mutable_sensor_model()->set_max_range_m(0.5);
    SessionConfig short_config;
    short_config.sensor_model.max_range_m = 0.5;
    EXPECT_NEAR(OneCloudBlockBytes(short_config), 64.0 * VoxelStore::kBytesPerBlock, 1e-6);   // 4 blocks an axis
    ASSERT_GT(static_cast<double>(map_bytes), (256 << 10) + OneCloudBlockBytes(short_config)) << map_bytes;
    EXPECT_NE(SessionOf(snapshot, size_t{256} << 10, &error), nullptr) << error;   // 5 m: within one cloud
    EXPECT_NE(SessionOf(short_range, ~size_t{0}, &error), nullptr) << error;
    EXPECT_EQ(SessionOf(short_range, size_t{256} << 10, &error), nullptr);
    EXPECT_NE(error.find("MiB of voxel blocks"), std::string::npos) << error;
  }
  // The newest snapshot on disk replaced by the short-range one, framed as the planner
  // frames it.
  const std::string session_dir = options.path + "/sessions/session-robot";
  std::string newest;
  for (const auto& f : fs::directory_iterator(session_dir)) {
    const std::string name = f.path().filename().string();
    if (name.rfind("snapshot-", 0) == 0 && (newest.empty() || name.size() > newest.size() ||
                                            (name.size() == newest.size() && name > newest))) {
      newest = name;
    }
  }
  ASSERT_FALSE(newest.empty());
  {
    RecordFile file;
    fs::remove(session_dir + "/" + newest);
    ASSERT_TRUE(file.Create(session_dir + "/" + newest, "SAVESNP1", true, &error)) << error;
    ASSERT_TRUE(file.Append(short_range.SerializeAsString(), &error)) << error;
  }
  const Restored roomy = RestoreWithLimit(options, 2 * map_bytes);
  EXPECT_EQ(roomy.sessions, 1u);
  EXPECT_EQ(roomy.report.unreadable, 0u);
  const Restored tight = RestoreWithLimit(options, size_t{256} << 10);
  EXPECT_EQ(tight.sessions, 0u);
  EXPECT_EQ(tight.report.unreadable, 1u);
  EXPECT_FALSE(fs::exists(session_dir));
  EXPECT_TRUE(SetAside(options.path, "robot"));
}

/* The journal's scans are bounded the same way: once the restored map holds the limit, the
   next scan does not apply and the replay ends there, as at a torn tail. Two captures in
   the journal: both replay under a roomy limit, the first alone under 1 MiB. */
TEST(DataDirTest, AJournalsScansStopApplyingOnceTheMapHoldsTheLimit) {
  DataDir::Options options;
  options.path = TempDir("replay_limit");
  options.snapshot_every = 1000;   // both captures in the journal
  std::string error;
  {
    DataDir dir(options);
    ASSERT_TRUE(dir.Open(&error)) << error;
    auto session = std::make_shared<Session>("robot", "", SessionConfig{});
    ASSERT_TRUE(dir.AddSession(session.get(), &error)) << error;
    Episode episode(session.get());
    episode.Capture();
    episode.Capture();
  }
  const Restored roomy = RestoreWithLimit(options, ~size_t{0});
  EXPECT_EQ(roomy.sessions, 1u);
  EXPECT_EQ(roomy.scans, 2u);
  EXPECT_EQ(roomy.report.torn_tails, 0u);
  // A restore that stops early writes a new generation from what it restored, so the
  // tight one comes last, and what it cut stays cut.
  const Restored tight = RestoreWithLimit(options, size_t{1} << 20);
  EXPECT_EQ(tight.sessions, 1u);
  EXPECT_EQ(tight.scans, 1u);
  EXPECT_EQ(tight.report.torn_tails, 1u);
  EXPECT_EQ(tight.report.records, 1u);
  const Restored after = RestoreWithLimit(options, ~size_t{0});
  EXPECT_EQ(after.scans, 1u);
  EXPECT_EQ(after.report.torn_tails, 0u);
}

}  // namespace
}  // namespace save::planner
