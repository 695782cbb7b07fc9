// A strategy and a gain metric of our own (tests/plugins), registered in a planner built
// outside the tree, run a whole episode through the real servers and the CLI: the
// worked example of docs/architecture.md, followed once.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "client/csv.h"
#include "run_cli.h"
#include "two_servers.h"

namespace save {
namespace {

using testing::RunSave;

class PluginEpisodeTest : public testing::TwoServersTest {};   // the planner is save-planner-example

TEST_F(PluginEpisodeTest, TheCustomStrategyRunsAWholeEpisodeAndTheCustomMetricScoresItsViews) {
  // The planner lists both, after the built-ins; the CLI prints the same table.
  v1::ListStrategiesResponse listing;
  ASSERT_TRUE(planner_stub_->ListStrategies(Context().get(), v1::ListStrategiesRequest(), &listing).ok());
  ASSERT_EQ(listing.strategies_size(), 5);
  EXPECT_EQ(listing.strategies(0).name(), "s-ave");
  EXPECT_EQ(listing.strategies(4).name(), "wide-ave");
  EXPECT_EQ(listing.strategies(4).label(), "Wide AVE");
  EXPECT_EQ(listing.gain_metrics(listing.gain_metrics_size() - 1).name(), "rays-in-box");
  std::string out;
  ASSERT_EQ(RunSave({"strategies", "--planner", planner_->address()}, &out), 0) << out;
  EXPECT_NE(out.find("| wide-ave | Wide AVE |"), std::string::npos) << out;
  EXPECT_NE(out.find("| rays-in-box |"), std::string::npos) << out;

  // A whole episode with it, by `save explore` against these servers.
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("plugin_episode_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  ASSERT_EQ(RunSave({"explore", "--world", "unit_room", "--strategy", "wide-ave", "--planner", planner_->address(), "--sim",
                     sim_->address(), "--out", dir.string(), "--no-oracle"},
                    &out),
            0)
      << out;
  std::ifstream summary_file(dir / "summary.json");
  std::stringstream summary;
  summary << summary_file.rdbuf();
  EXPECT_NE(summary.str().find("\"strategy\": \"wide-ave\""), std::string::npos) << summary.str();
  EXPECT_NE(summary.str().find("DONE_REASON_"), std::string::npos) << summary.str();

  // Every object view it answered sits on AVE's circle plus 0.5 m: R' = sqrt(X'^2 + Y'^2)
  // with X' = observed x / 2 + offset 0.1 + clearance 0.6, likewise Y'.
  std::ifstream decisions(dir / "decisions.csv");
  std::string line;
  ASSERT_TRUE(std::getline(decisions, line));
  const std::vector<std::string> header = client::CsvSplit(line);
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  int object_views = 0;
  while (std::getline(decisions, line)) {
    const std::vector<std::string> row = client::CsvSplit(line);
    if (row.at(column.at("goal_kind")) != "GOAL_KIND_OBJECT_VIEW") continue;
    ++object_views;
    const double x = std::stod(row.at(column.at("observed_x"))) / 2 + 0.7;
    const double y = std::stod(row.at(column.at("observed_y"))) / 2 + 0.7;
    EXPECT_NEAR(std::stod(row.at(column.at("radius_m"))), std::hypot(x, y) + 0.5, 2e-3) << line;
  }
  EXPECT_GE(object_views, 1);

  // The custom metric through NextBestView: whole numbers of rays, at most 320 x 240.
  v1::ListObjectsRequest objects_request;
  objects_request.set_session_id("explore");
  v1::ListObjectsResponse objects;
  ASSERT_TRUE(planner_stub_->ListObjects(Context().get(), objects_request, &objects).ok());
  ASSERT_GT(objects.objects_size(), 0);
  v1::NextBestViewRequest request;
  request.set_session_id("explore");
  request.set_strategy("wide-ave");
  request.set_gain_metric("rays-in-box");
  request.set_target_instance_id(objects.objects(0).instance_id());
  request.mutable_robot_pose()->set_x(0.0);
  v1::NextBestViewResponse decision;
  request.mutable_parameters()->set_gain_threshold(1);   // an answer with its candidates, not DONE
  ASSERT_TRUE(planner_stub_->NextBestView(Context().get(), request, &decision).ok());
  ASSERT_FALSE(decision.done()) << decision.done_detail();
  ASSERT_GT(decision.candidates_size(), 0);
  for (const v1::Candidate& c : decision.candidates()) {
    EXPECT_EQ(c.gain(), std::floor(c.gain()));
    EXPECT_LE(c.gain(), 320.0 * 240.0);
  }
  // The answer is the best reachable candidate, ranked first: some of its rays meet the box.
  EXPECT_EQ(decision.candidates(0).reachability(), v1::REACHABILITY_REACHABLE);
  EXPECT_GT(decision.candidates(0).gain(), 0.0);
}

TEST_F(PluginEpisodeTest, ThePlainPlannerDoesNotKnowThem) {
  std::string out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--strategy", "wide-ave", "--out",
                     ::testing::TempDir() + "/plugin_unknown", "--no-oracle"},
                    &out),
            2);
  EXPECT_NE(out.find("--strategy: unknown strategy 'wide-ave' (the planner knows: s-ave, ave, frontier"),
            std::string::npos)
      << out;
}

}  // namespace
}  // namespace save
