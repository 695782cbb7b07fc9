#include "server/core/session_store.h"

#include <thread>

#include <gtest/gtest.h>

namespace save::planner {
namespace {

TEST(SessionStoreTest, CreatesFindsAndErases) {
  SessionStore store(4);
  SessionConfig config;
  config.resolution_m = 0.1;
  const auto named = store.Create("robot1", config);
  ASSERT_NE(named.session, nullptr);
  EXPECT_EQ(named.session->id(), "robot1");
  EXPECT_EQ(store.Find("robot1")->config().resolution_m, 0.1);
  EXPECT_EQ(store.Create("robot1", config).error, SessionStore::CreateError::kAlreadyExists);
  EXPECT_TRUE(store.Erase("robot1"));
  EXPECT_FALSE(store.Erase("robot1"));
  EXPECT_EQ(store.Find("robot1"), nullptr);
}

TEST(SessionStoreTest, ChoosesIdsThatAreFreeAndRespectsTheLimit) {
  SessionStore store(3);
  ASSERT_NE(store.Create("s1", {}).session, nullptr);
  const auto a = store.Create("", {});
  const auto b = store.Create("", {});
  ASSERT_NE(a.session, nullptr);
  ASSERT_NE(b.session, nullptr);
  EXPECT_EQ(a.session->id(), "s2");  // "s1" is taken by the client's choice
  EXPECT_EQ(b.session->id(), "s3");
  EXPECT_EQ(store.Create("", {}).error, SessionStore::CreateError::kFull);
  EXPECT_EQ(store.size(), 3u);
}

TEST(SessionStoreTest, ConcurrentCreatesGiveDistinctIds) {
  SessionStore store(1000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&store] {
      for (int i = 0; i < 100; ++i) ASSERT_NE(store.Create("", {}).session, nullptr);
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(store.size(), 400u);
}

}  // namespace
}  // namespace save::planner
