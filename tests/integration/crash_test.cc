// Sessions survive kill -9: an exploration episode whose planner is killed with SIGKILL at
// 20 random moments, and restarted each time on the same data dir, ends with exactly the
// map (and the decisions) of the same episode run without kills. And each acknowledged
// change was synced to disk before its answer.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "client/channel.h"
#include "client/server_process.h"
#include "run_cli.h"
#include "save/v1/planner.grpc.pb.h"

namespace save {
namespace {

using client::ServerProcess;
namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/crash_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/* The columns of a CSV file that do not measure wall time, line by line. */
std::string WithoutTimings(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, header, out;
  std::getline(in, header);
  std::vector<bool> keep;
  std::istringstream names(header);
  for (std::string name; std::getline(names, name, ',');) {
    keep.push_back(name.find("wall") == std::string::npos && name.find("_ms") == std::string::npos);
  }
  for (std::getline(in, line, '\n'), out = header + "\n"; !in.fail() || !line.empty(); std::getline(in, line)) {
    std::istringstream cells(line);
    size_t i = 0;
    for (std::string cell; std::getline(cells, cell, ',');) {
      if (i < keep.size() && keep[i]) out += cell + ",";
      ++i;
    }
    out += "\n";
    if (in.eof()) break;
  }
  return out;
}

bool Healthy(const std::string& address) {
  return client::CheckHealth(*client::MakeChannel(address), "save.v1.Planner", std::chrono::seconds(2)).status == "SERVING";
}

class CrashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = TempPath("planner.yaml");
    // Small generations, so the kills also land around snapshots and on replays.
    std::ofstream(config_) << "planner:\n  snapshot_every: 25\n";
    sim_ = std::make_unique<ServerProcess>(SAVE_SIM_BIN, std::vector<std::string>{"--worlds", SAVE_WORLDS_DIR},
                                           TempPath("sim.log"));
    std::string error;
    ASSERT_TRUE(sim_->Start(std::chrono::seconds(30), &error)) << error;
  }

  std::unique_ptr<ServerProcess> Planner(const std::string& data_dir, int port, const std::string& log) {
    std::vector<std::string> args = {"--config", config_, "--data-dir", data_dir};
    if (port > 0) args.insert(args.end(), {"--listen", "127.0.0.1:" + std::to_string(port)});
    auto planner = std::make_unique<ServerProcess>(SAVE_PLANNER_BIN, args, log);
    std::string error;
    EXPECT_TRUE(planner->Start(std::chrono::seconds(60), &error)) << error;
    return planner;
  }

  std::vector<std::string> ExploreArgs(const std::string& planner, const std::string& out) {
    return {SAVE_CLI_BIN, "explore", "--world", "apartment_4", "--planner", planner, "--sim", sim_->address(),
            "--out", out, "--no-oracle", "--reconnect-s", "120"};
  }

  std::string config_;
  std::unique_ptr<ServerProcess> sim_;
};

TEST_F(CrashTest, AnEpisodeWhosePlannerIsKilledTwentyTimesEndsWithTheMapOfOneThatWasNot) {
  // The reference: the same episode, its planner never killed.
  const std::string reference = TempPath("reference");
  {
    auto planner = Planner(TempPath("reference_data"), 0, TempPath("reference_planner.log"));
    std::vector<std::string> args = ExploreArgs(planner->address(), reference);
    args.erase(args.begin());
    std::string out;
    ASSERT_EQ(testing::RunSave(args, &out), 0) << out;
  }

  const std::string data_dir = TempPath("killed_data");
  const std::string killed = TempPath("killed");
  auto planner = Planner(data_dir, 0, TempPath("killed_planner_0.log"));
  const int port = planner->port();
  std::string error;
  const pid_t explore = client::SpawnProcess(ExploreArgs(planner->address(), killed), TempPath("explore.log"), "", &error);
  ASSERT_GT(explore, 0) << error;
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> pause_ms(50, 600);
  int kills = 0, status = 0;
  bool finished = false;
  for (int k = 0; k < 20; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms(rng)));
    if (::waitpid(explore, &status, WNOHANG) == explore) {
      finished = true;
      break;
    }
    EXPECT_EQ(planner->Kill(), 128 + SIGKILL);
    ++kills;
    planner = Planner(data_dir, port, TempPath("killed_planner_" + std::to_string(k + 1) + ".log"));
    ASSERT_TRUE(Healthy(planner->address()));
  }
  if (!finished) ::waitpid(explore, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << ReadFile(TempPath("explore.log"));
  ASSERT_EQ(WEXITSTATUS(status), 0) << ReadFile(TempPath("explore.log"));
  EXPECT_EQ(kills, 20) << "the episode ended before the 20th kill; make it longer";

  // Exactly the same map, and the same decisions and timeline (but for wall times).
  const std::string map = ReadFile(reference + "/map.ot");
  ASSERT_GT(map.size(), 100000u);
  EXPECT_TRUE(ReadFile(killed + "/map.ot") == map) << "the maps differ";
  EXPECT_EQ(WithoutTimings(ReadFile(killed + "/decisions.csv")), WithoutTimings(ReadFile(reference + "/decisions.csv")));
  EXPECT_EQ(WithoutTimings(ReadFile(killed + "/timeline.csv")), WithoutTimings(ReadFile(reference + "/timeline.csv")));
  // The restarts said what they restored; some found a torn journal tail.
  size_t restored = 0;
  for (int k = 1; k <= kills; ++k) {
    const std::string log = ReadFile(TempPath("killed_planner_" + std::to_string(k) + ".log"));
    restored += log.find("restored 1 session(s)") != std::string::npos;
  }
  EXPECT_GE(restored, static_cast<size_t>(kills - 1));   // the first kill may come before the session exists
}

/* fdatasync calls a planner made, by strace's count. */
int SyncsOf(const std::string& strace_log) {
  const std::string text = ReadFile(strace_log);
  int count = 0;
  for (size_t at = text.find("fdatasync("); at != std::string::npos; at = text.find("fdatasync(", at + 1)) ++count;
  return count;
}

// The fsync policy: with `fsync: true` (the default) every acknowledged change is synced
// before the planner answers; with `fsync: false`, none is.
TEST_F(CrashTest, EachAcknowledgedChangeIsSyncedUnlessTheConfigSaysOtherwise) {
  for (const bool sync : {true, false}) {
    const std::string config = TempPath(sync ? "sync.yaml" : "nosync.yaml");
    std::ofstream(config) << "planner:\n  fsync: " << (sync ? "true" : "false") << "\n";
    const std::string trace = TempPath(sync ? "sync.strace" : "nosync.strace");
    // The planner under strace, which records each fdatasync as it returns.
    const std::string wrapper = TempPath("under_strace.sh");
    std::ofstream(wrapper) << "#!/bin/sh\nexec /usr/bin/strace -f -e trace=fdatasync -o \"$TRACE\" " << SAVE_PLANNER_BIN
                           << " \"$@\"\n";
    fs::permissions(wrapper, fs::perms::owner_all);
    ::setenv("TRACE", trace.c_str(), 1);
    ServerProcess planner(wrapper, {"--config", config, "--data-dir", TempPath(sync ? "sync_data" : "nosync_data")},
                          TempPath(sync ? "sync.log" : "nosync.log"));
    std::string error;
    ASSERT_TRUE(planner.Start(std::chrono::seconds(60), &error)) << error;
    auto stub = v1::Planner::NewStub(client::MakeChannel(planner.address()));
    const int before = SyncsOf(trace);
    v1::CreateSessionRequest create;
    create.set_session_id("robot");
    v1::CreateSessionResponse created;
    grpc::ClientContext c1;
    ASSERT_TRUE(stub->CreateSession(&c1, create, &created).ok());
    const int after_create = SyncsOf(trace);
    v1::NextBestViewRequest nbv;
    nbv.set_session_id("robot");
    nbv.mutable_robot_pose();
    for (int i = 0; i < 5; ++i) {
      v1::NextBestViewResponse decision;
      grpc::ClientContext c;
      ASSERT_TRUE(stub->NextBestView(&c, nbv, &decision).ok());
      // strace writes each call as it returns: the answer came after the sync.
      if (sync) {
        EXPECT_GE(SyncsOf(trace), after_create + i + 1) << "decision " << i;
      }
    }
    const int total = SyncsOf(trace) - before;
    if (sync) {
      EXPECT_GE(total, 2 + 5);   // the new session's files and directory, then one per decision
    } else {
      EXPECT_EQ(total, 0);
    }
    planner.Kill();   // strace does not pass SIGTERM on as the planner's own shutdown wants
  }
}

}  // namespace
}  // namespace save
