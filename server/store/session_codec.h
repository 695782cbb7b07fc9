// A session's state and changes as the data dir's messages (proto/save/store/v1), and
// back: exact, so a session restored from a snapshot and its journal is the session that
// was written.
#pragma once

#include <memory>
#include <string>

#include "save/store/v1/journal.pb.h"
#include "server/session/session.h"

namespace save::planner {

store::v1::Record RecordOfScan(const std::string& scan_id, const LabelledCloud& cloud);
store::v1::Record RecordOfDecision(const DecisionCommit& commit);
store::v1::Record RecordOfOutcome(const OutcomeReport& report);

LabelledCloud CloudOf(const store::v1::Scan& scan);
DecisionCommit CommitOf(const store::v1::Decision& decision);
OutcomeReport ReportOf(const store::v1::Outcome& outcome);

store::v1::Exploration ToRecord(const ExplorationState& state);
ExplorationState FromRecord(const store::v1::Exploration& record);

/* Everything of a session (hold its mutex). */
store::v1::Snapshot SnapshotOf(const Session& session);
/* The most voxel-block bytes one cloud can add to a session's map: the blocks within its
   rays' reach of the sensor (a cube twice the session's max_range_m across). */
double OneCloudBlockBytes(const SessionConfig& config);
/* The session a snapshot describes; null with `error` when it does not make one (a
   setting out of range, a map that does not import, or whose voxel blocks would take
   more than `max_map_bytes` and one cloud more (OneCloudBlockBytes of its settings): a few
   bytes of octree can name gigabytes of them). */
std::shared_ptr<Session> SessionOf(const store::v1::Snapshot& snapshot, size_t max_map_bytes, std::string* error);

/* Applies one journal record to a session (no log attached); false with `error` when the
   record does not apply, which a journal the planner wrote never holds: a scan does not
   apply either once the session's map holds `max_map_bytes` (as SessionOf's bound). */
bool Replay(const store::v1::Record& record, Session* session, size_t max_map_bytes, std::string* error);

}  // namespace save::planner
