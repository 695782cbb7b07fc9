#include "server/session/session_store.h"

#include <set>
#include <thread>

#include <gtest/gtest.h>

namespace save::planner {
namespace {

std::shared_ptr<Session> NewSession(const std::string& id, const std::string& owner = "") {
  return std::make_shared<Session>(id, owner, SessionConfig{});
}

TEST(SessionStoreTest, AddsFindsAndErases) {
  SessionStore store(4);
  SessionConfig config;
  config.resolution_m = 0.1;
  ASSERT_EQ(store.Add(std::make_shared<Session>("robot1", "alice", config)), SessionStore::AddError::kNone);
  EXPECT_EQ(store.Find("robot1")->config().resolution_m, 0.1);
  EXPECT_EQ(store.Find("robot1")->owner(), "alice");
  EXPECT_EQ(store.Add(NewSession("robot1")), SessionStore::AddError::kAlreadyExists);
  EXPECT_NE(store.Erase("robot1"), nullptr);
  EXPECT_EQ(store.Erase("robot1"), nullptr);
  EXPECT_EQ(store.Find("robot1"), nullptr);
}

TEST(SessionStoreTest, RespectsTheLimit) {
  SessionStore store(2);
  EXPECT_EQ(store.Add(NewSession("a")), SessionStore::AddError::kNone);
  EXPECT_EQ(store.Add(NewSession("b")), SessionStore::AddError::kNone);
  EXPECT_EQ(store.Add(NewSession("c")), SessionStore::AddError::kFull);
  EXPECT_EQ(store.size(), 2u);
}

TEST(SessionStoreTest, RandomIdsAre32HexDigitsAndDistinct) {
  std::set<std::string> ids;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = SessionStore::RandomId();
    ASSERT_EQ(id.size(), 32u);
    ASSERT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos) << id;
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 1000u);
}

TEST(SessionStoreTest, ConcurrentAddsAllLand) {
  SessionStore store(1000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&store] {
      for (int i = 0; i < 100; ++i) {
        ASSERT_EQ(store.Add(NewSession(SessionStore::RandomId())), SessionStore::AddError::kNone);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(store.size(), 400u);
}

}  // namespace
}  // namespace save::planner

namespace save::planner {
namespace {

TEST(SessionDecideTest, ChecksTheRequestAgainstTheSessionAndChangesNothing) {
  Session session("s", "", SessionConfig{});
  const Ontology ontology;
  NbvRequest request;
  request.strategy = FindStrategy("s-ave");
  request.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  // Keys are 16 bit around the origin: at 5 cm the map reaches 32768 x 0.05 = 1638.4 m.
  request.robot = {2000.0, 0.0, 0.0};
  EXPECT_EQ(session.Decide(request, ontology).status, Session::DecideAnswer::Status::kPoseOutsideMap);
  request.robot = {0.0, 0.0, 0.0};
  request.target_id = 42;
  const Session::DecideAnswer unknown = session.Decide(request, ontology);
  EXPECT_EQ(unknown.status, Session::DecideAnswer::Status::kUnknownTarget);
  EXPECT_EQ(unknown.error, "the session knows no object 42");
  request.target_id = 0;
  // An empty map: no object and no frontier, so the episode is done at once.
  const Session::DecideAnswer done = session.Decide(request, ontology);
  ASSERT_EQ(done.status, Session::DecideAnswer::Status::kDecided);
  EXPECT_TRUE(done.decision.done);
  EXPECT_EQ(session.counters().decisions, 0u);   // kept only by CommitDecision
}

}  // namespace
}  // namespace save::planner
