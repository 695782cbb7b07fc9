#include "server/store/data_dir.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>

#include "common/log.h"
#include "server/store/record_file.h"
#include "server/store/session_codec.h"

namespace save::planner {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kJournalMagic = "SAVEJNL1";
constexpr std::string_view kSnapshotMagic = "SAVESNP1";
constexpr const char* kSessionPrefix = "session-";
constexpr const char* kDeletingPrefix = "deleting-";
constexpr const char* kCreatingPrefix = "creating-";

std::string SnapshotName(uint64_t generation) { return "snapshot-" + std::to_string(generation); }
std::string JournalName(uint64_t generation) { return "journal-" + std::to_string(generation); }

/* The generation in a file name "PREFIX-N", or -1. */
int64_t GenerationOf(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size() || name.size() - prefix.size() > 18) return -1;
  int64_t n = 0;
  for (size_t i = prefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    n = n * 10 + (name[i] - '0');
  }
  return n;
}

/* The snapshot file's bytes: the magic and one framed record. */
std::string FramedSnapshot(const std::string& payload) {
  std::string out(kSnapshotMagic);
  char header[8];
  const uint32_t length = static_cast<uint32_t>(payload.size()), crc = Crc32c(payload);
  for (int i = 0; i < 4; ++i) {
    header[i] = static_cast<char>((length >> (8 * i)) & 0xFF);
    header[4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  }
  out.append(header, 8);
  out += payload;
  return out;
}

bool RemoveTree(const fs::path& path, std::string* error) {
  std::error_code ec;
  fs::remove_all(path, ec);
  if (ec) {
    *error = "cannot remove '" + path.string() + "': " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

/* One session's journal: the SessionLog its changes go to, and its snapshots. */
class SessionJournal final : public SessionLog {
 public:
  SessionJournal(std::string dir, const DataDir::Options& options) : dir_(std::move(dir)), options_(options) {}

  /* Starts generation `generation`: writes the session as its snapshot, then an empty
     journal, then deletes the generations before it. */
  bool StartGeneration(const Session& session, uint64_t generation, std::string* error) {
    const std::string payload = SnapshotOf(session).SerializeAsString();
    if (payload.size() > RecordFile::kMaxRecordBytes) {
      *error = "a snapshot of " + std::to_string(payload.size() >> 20) + " MiB is more than a record holds";
      return false;
    }
    // The new generation's empty journal first, then its snapshot, whose rename (synced,
    // with the directory) commits the generation: a crash or a failure before that leaves
    // the old generation whole and in use, and the half-made files are taken away.
    const std::string journal_path = dir_ + "/" + JournalName(generation);
    const std::string snapshot_path = dir_ + "/" + SnapshotName(generation);
    RecordFile journal;
    if (!journal.Create(journal_path, kJournalMagic, options_.sync, error) ||
        !WriteFileAtomically(snapshot_path, FramedSnapshot(payload), options_.sync, error)) {
      std::error_code ec;
      fs::remove(journal_path, ec);
      fs::remove(snapshot_path, ec);
      return false;
    }
    file_ = std::move(journal);
    generation_ = generation;
    changes_ = 0;
    DropGenerationsOtherThan(generation);
    return true;
  }

  /* Continues generation `generation` after a restore: appends after `valid_bytes`. */
  bool Resume(uint64_t generation, uint64_t valid_bytes, size_t changes, std::string* error) {
    generation_ = generation;
    changes_ = changes;
    return file_.OpenForAppend(dir_ + "/" + JournalName(generation), valid_bytes, options_.sync, error);
  }

  bool LogScan(const std::string& scan_id, const LabelledCloud& cloud, std::string* error) override {
    return Append(RecordOfScan(scan_id, cloud), error);
  }
  bool LogDecision(const DecisionCommit& commit, std::string* error) override {
    return Append(RecordOfDecision(commit), error);
  }
  bool LogOutcome(const OutcomeReport& report, std::string* error) override {
    return Append(RecordOfOutcome(report), error);
  }

  void Applied(const Session& session) override {
    if (changes_ < options_.snapshot_every && file_.size() < options_.snapshot_bytes) return;
    // The change is in the journal already: a snapshot that fails only costs replay time.
    std::string error;
    if (!StartGeneration(session, generation_ + 1, &error)) {
      SAVE_LOG(kWarning) << "session '" << session.id() << "': could not write a snapshot (" << error
                         << "); its journal goes on";
      changes_ = 0;   // try again after as many changes
    }
  }

  /* Removes the files of every other generation (older ones, and the leftovers of one
     that was not committed) and temporary files. */
  void DropGenerationsOtherThan(uint64_t generation) {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const auto& entry : fs::directory_iterator(dir_, ec)) {
      const std::string name = entry.path().filename().string();
      const int64_t s = GenerationOf(name, "snapshot-"), j = GenerationOf(name, "journal-");
      const bool other = (s >= 0 && static_cast<uint64_t>(s) != generation) || (j >= 0 && static_cast<uint64_t>(j) != generation);
      const bool temporary = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
      if (other || temporary) stale.push_back(entry.path());
    }
    for (const fs::path& p : stale) fs::remove(p, ec);
  }

  const std::string& dir() const { return dir_; }

 private:
  bool Append(const store::v1::Record& record, std::string* error) {
    if (!file_.Append(record.SerializeAsString(), error)) return false;
    ++changes_;
    return true;
  }

  const std::string dir_;
  const DataDir::Options& options_;
  RecordFile file_;
  uint64_t generation_ = 0;
  size_t changes_ = 0;   // records in the current generation
};

DataDir::DataDir(Options options) : options_(std::move(options)) {}
DataDir::~DataDir() = default;

std::string DataDir::SessionPath(const std::string& id) const {
  // Ids may be "." or ".."; the prefix keeps every one a plain name inside sessions/.
  return options_.path + "/sessions/" + kSessionPrefix + id;
}

bool DataDir::Open(std::string* error) {
  std::error_code ec;
  fs::create_directories(options_.path + "/sessions", ec);
  if (ec) {
    *error = "cannot create the data dir '" + options_.path + "/sessions': " + ec.message();
    return false;
  }
  return true;
}

bool DataDir::AddSession(Session* session, std::string* error) {
  const std::string final_dir = SessionPath(session->id());
  const std::string tmp_dir = options_.path + "/sessions/" + kCreatingPrefix + session->id();
  std::error_code ec;
  fs::remove_all(tmp_dir, ec);
  if (!fs::create_directory(tmp_dir, ec)) {
    *error = "cannot create '" + tmp_dir + "': " + ec.message();
    return false;
  }
  auto journal = std::make_unique<SessionJournal>(tmp_dir, options_);
  if (!journal->StartGeneration(*session, 0, error)) {
    RemoveTree(tmp_dir, error);
    return false;
  }
  fs::rename(tmp_dir, final_dir, ec);
  if (ec) {
    *error = "cannot create the session's directory: " + ec.message();
    std::string ignored;
    RemoveTree(tmp_dir, &ignored);
    return false;
  }
  // From here a failure must take the directory away again: the create is answered as
  // failed, so it must not come back at the next start.
  const auto undo = [&] {
    std::string ignored;
    RemoveTree(final_dir, &ignored);
    if (options_.sync) SyncDirectory(options_.path + "/sessions", &ignored);
    return false;
  };
  if (options_.sync && !SyncDirectory(options_.path + "/sessions", error)) return undo();
  // The journal writes into the directory under its final name from now on.
  auto attached = std::make_unique<SessionJournal>(final_dir, options_);
  const uint64_t journal_bytes = fs::file_size(final_dir + "/" + JournalName(0), ec);
  if (ec) {
    *error = "cannot read back the new journal: " + ec.message();
    return undo();
  }
  if (!attached->Resume(0, journal_bytes, 0, error)) return undo();
  session->set_log(attached.get());
  std::lock_guard<std::mutex> lock(mutex_);
  journals_[session->id()] = std::move(attached);
  return true;
}

bool DataDir::RemoveSession(Session* session, std::string* error) {
  // The rename is the delete: until it is durable the session keeps its journal, so a
  // delete that fails leaves the session as it was, logging its changes.
  const std::string dir = SessionPath(session->id());
  const std::string gone = options_.path + "/sessions/" + kDeletingPrefix + session->id();
  SessionLog* journal_of_session = nullptr;
  {
    std::lock_guard<std::mutex> session_lock(session->mutex());
    std::error_code ec;
    fs::remove_all(gone, ec);
    fs::rename(dir, gone, ec);
    if (ec) {
      *error = "cannot remove the session's directory: " + ec.message();
      return false;
    }
    if (options_.sync && !SyncDirectory(options_.path + "/sessions", error)) {
      fs::rename(gone, dir, ec);   // not durable: take it back, the session stays
      return false;
    }
    journal_of_session = session->log();
    session->set_log(nullptr);
  }
  std::unique_ptr<SessionJournal> journal;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = journals_.find(session->id());
    if (it != journals_.end() && it->second.get() == journal_of_session) {
      journal = std::move(it->second);
      journals_.erase(it);
    }
  }
  journal.reset();
  std::string ignored;
  if (!RemoveTree(gone, &ignored)) {
    // The delete is durable already; the next start finishes the removal.
    SAVE_LOG(kWarning) << "data dir: " << ignored << "; it is removed at the next start";
  }
  return true;
}

DataDir::RestoreReport DataDir::Restore(std::vector<std::shared_ptr<Session>>* sessions) {
  const auto start = std::chrono::steady_clock::now();
  RestoreReport report;
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(options_.path + "/sessions", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kDeletingPrefix, 0) == 0 || name.rfind(kCreatingPrefix, 0) == 0) {
      // A delete acknowledged (or a create not acknowledged) before a crash: finish it.
      fs::remove_all(entry.path(), ec);
    } else if (name.rfind(kSessionPrefix, 0) == 0 && entry.is_directory()) {
      dirs.push_back(entry.path().string());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  for (const std::string& dir : dirs) {
    std::shared_ptr<Session> session;
    std::string error;
    if (RestoreOne(dir, &session, &report, &error)) {
      sessions->push_back(std::move(session));
      ++report.sessions;
      continue;
    }
    ++report.unreadable;
    const std::string aside = options_.path + "/unreadable-" + fs::path(dir).filename().string() + "-" +
                              std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
    fs::rename(dir, aside, ec);
    SAVE_LOG(kError) << "data dir: cannot restore '" << dir << "' (" << error << "); moved it to '" << aside << "'";
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

bool DataDir::RestoreOne(const std::string& dir, std::shared_ptr<Session>* session, RestoreReport* report,
                         std::string* error) {
  std::vector<int64_t> generations;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const int64_t g = GenerationOf(entry.path().filename().string(), "snapshot-");
    if (g >= 0) generations.push_back(g);
  }
  std::sort(generations.rbegin(), generations.rend());
  const std::string id = fs::path(dir).filename().string().substr(std::string(kSessionPrefix).size());
  for (const int64_t generation : generations) {
    RecordFile::Contents snapshot_file;
    store::v1::Snapshot snapshot;
    std::string problem;
    const std::string snapshot_path = dir + "/" + SnapshotName(generation);
    if (!RecordFile::Read(snapshot_path, kSnapshotMagic, &snapshot_file, &problem) || snapshot_file.records.size() != 1 ||
        !snapshot_file.tail_problem.empty() || !snapshot.ParseFromString(snapshot_file.records[0]) ||
        snapshot.session_id() != id) {
      SAVE_LOG(kWarning) << "data dir: '" << snapshot_path << "' is not a whole snapshot of session '" << id
                         << "'; trying an older one";
      continue;
    }
    std::shared_ptr<Session> restored = SessionOf(snapshot, options_.max_map_bytes, &problem);
    if (!restored) {
      *error = "'" + snapshot_path + "': " + problem;
      return false;
    }
    // The journal of that generation: every record up to a torn tail, read one at a time
    // (it can hold hundreds of megabytes of clouds).
    const std::string journal_path = dir + "/" + JournalName(generation);
    auto journal = std::make_unique<SessionJournal>(dir, options_);
    RecordReader reader;
    const bool readable = fs::exists(journal_path) && reader.Open(journal_path, kJournalMagic, &problem);
    if (fs::exists(journal_path) && !readable) {
      SAVE_LOG(kWarning) << "data dir: " << problem << "; session '" << id << "' restarts its journal";
    }
    size_t replayed = 0;
    std::string stop;   // why the replay ended before the journal did
    for (std::string_view bytes; readable && reader.Next(&bytes);) {
      store::v1::Record record;
      if (!record.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) ||
          !Replay(record, restored.get(), options_.max_map_bytes, &problem)) {
        // A record that passed its checksum but does not apply was never written by a
        // planner that applied it: stop there, as at a torn tail.
        stop = "record " + std::to_string(replayed + 1) + " does not apply (" + problem + ")";
        break;
      }
      ++replayed;
    }
    if (stop.empty()) stop = reader.tail_problem();
    report->records += replayed;
    if (!stop.empty()) {
      ++report->torn_tails;
      SAVE_LOG(kWarning) << "data dir: the journal of session '" << id << "' ends in " << stop << " after "
                         << replayed << " record(s); the rest (" << reader.file_bytes() - reader.valid_bytes()
                         << " bytes) is dropped";
    }
    bool attached = false;
    if (readable && reader.tail_problem() == stop) {   // not stopped by a record that did not apply
      attached = journal->Resume(generation, reader.valid_bytes(), replayed, &problem);
    }
    // A journal that cannot be continued (or a record that did not apply): start a new
    // generation from the state restored so far, which also drops the bad bytes.
    if (!attached && !journal->StartGeneration(*restored, generation + 1, &problem)) {
      *error = problem;
      return false;
    }
    if (attached) journal->DropGenerationsOtherThan(generation);
    restored->set_log(journal.get());
    std::lock_guard<std::mutex> lock(mutex_);
    journals_[id] = std::move(journal);
    *session = std::move(restored);
    return true;
  }
  *error = "no readable snapshot";
  return false;
}

}  // namespace save::planner
