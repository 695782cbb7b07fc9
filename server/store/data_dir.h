// DataDir: the planner's sessions on disk, so that every acknowledged change survives a
// crash (docs/data-dir.md).
//
//   DIR/sessions/session-<id>/snapshot-<N>   the whole session when generation N began
//   DIR/sessions/session-<id>/journal-<N>    every change acknowledged since, in order
//
// A new session is written as its generation-0 snapshot (in a temporary directory renamed
// into place), before CreateSession answers. Each change is appended to the journal, and
// synced to disk, before the session applies it and the call answers (SessionLog). After
// `snapshot_every` changes, or once the journal outgrows `snapshot_bytes`, the session is
// written as the next generation's snapshot and a new journal begins; the old generation
// is deleted once the new one is durable. DeleteSession renames the directory away first,
// then removes it.
//
// Restore (at start-up, before serving): every session directory's newest readable
// snapshot, then its journal replayed. A journal's torn or corrupt tail — what a crash in
// the middle of an append leaves — is logged and cut off; the records before it stand.
// A session whose snapshot cannot be read is logged and left on disk, renamed aside.
//
// Thread-safety: AddSession, RemoveSession and the sessions' journals may be used from
// several threads (the journals each under their session's mutex); Restore runs alone.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/session/session.h"

namespace save::planner {

class SessionJournal;

class DataDir {
 public:
  struct Options {
    std::string path;
    bool sync = true;                        // fdatasync each record before it is acknowledged
    uint32_t snapshot_every = 200;           // changes per generation
    uint64_t snapshot_bytes = 512ull << 20;  // or journal bytes per generation
    // A snapshot whose map's voxel blocks would take more, and one cloud more
    // (OneCloudBlockBytes), is not restored (the session is set aside), and a journal's
    // scans stop applying once the map holds this much (the replay ends there, as at a
    // torn tail): the planner sets twice its planner.max_session_memory_mib, which no
    // session it wrote can have passed (it stops taking clouds at the budget; the snapshot
    // after the last one holds at most that cloud more).
    size_t max_map_bytes = ~size_t{0};
  };
  explicit DataDir(Options options);
  ~DataDir();

  /* Creates DIR/sessions when missing; false with `error`. */
  bool Open(std::string* error);

  struct RestoreReport {
    size_t sessions = 0;
    size_t records = 0;         // journal records replayed
    size_t torn_tails = 0;      // journals whose tail was cut
    size_t unreadable = 0;      // sessions set aside
    double seconds = 0.0;
  };
  /* Restores every session on disk into `sessions` (each with its journal attached). */
  RestoreReport Restore(std::vector<std::shared_ptr<Session>>* sessions);

  /* Writes a new session's first snapshot and attaches its journal. */
  bool AddSession(Session* session, std::string* error);
  /* Detaches the session's journal (hold no lock of it) and removes it from disk. */
  bool RemoveSession(Session* session, std::string* error);

  const Options& options() const { return options_; }

 private:
  std::string SessionPath(const std::string& id) const;
  bool RestoreOne(const std::string& dir, std::shared_ptr<Session>* session, RestoreReport* report, std::string* error);

  const Options options_;
  std::mutex mutex_;   // guards journals_
  std::map<std::string, std::unique_ptr<SessionJournal>> journals_;
};

}  // namespace save::planner
