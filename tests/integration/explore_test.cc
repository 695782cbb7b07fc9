// `save explore` end to end: the CLI starts its own save-planner and save-sim, runs an
// S-AvE episode in unit_room and writes its files; `save nbv` prints one decision of a
// running planner; argument errors exit 2.
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "client/csv.h"
#include "common/voxel_key.h"
#include "run_cli.h"
#include "two_servers.h"

namespace save {
namespace {

using testing::RunSave;

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/* The value of `"key": value` in summary.json (numbers and strings, unquoted); a test
   failure and "0" when the key is missing. */
std::string JsonValue(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": \"?([^\",\n]*)"))) {
    ADD_FAILURE() << "summary.json has no key " << key << ":\n" << json;
    return "0";
  }
  return m[1];
}

TEST(ExploreCliUsageTest, ArgumentErrorsExitTwoNamingTheFlag) {
  std::string out;
  EXPECT_EQ(RunSave({"explore", "--out", "/tmp/x"}, &out), 2);
  EXPECT_NE(out.find("--world is required"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room"}, &out), 2);
  EXPECT_NE(out.find("--out is required"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--strategy", "greedy"}, &out), 2);
  EXPECT_NE(out.find("--strategy"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--planner", "127.0.0.1:1"}, &out), 2);
  EXPECT_NE(out.find("both --planner and --sim"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--max-steps", "0"}, &out), 2);
  EXPECT_NE(out.find("--max-steps"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--planner", "127.0.0.1:1", "--sim",
                     "127.0.0.1:2", "--compute-threads", "1"},
                    &out),
            2);
  EXPECT_NE(out.find("--compute-threads sets the servers explore starts"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--compute-threads", "65"}, &out), 2);
  EXPECT_NE(out.find("--compute-threads must be in [0, 64]"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--views-per-object", "101"}, &out), 2);
  EXPECT_NE(out.find("--views-per-object must be an integer in [1, 100], got '101'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", "unit_room", "--out", "/tmp/x", "--depth-noise-m", "0.6"}, &out), 2);
  EXPECT_NE(out.find("--depth-noise-m must be a number in [0, 0.5], got '0.6'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", "/tmp/x", "--views-per-object", "-1"}, &out), 2);
  EXPECT_NE(out.find("--views-per-object must be an integer in [1, 100]"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--help"}, &out), 0);
  EXPECT_NE(out.find("timeline.csv"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"oracle"}, &out), 2);
  EXPECT_NE(out.find("--world is required"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"oracle", "--world", "unit_room", "--yaw-steps", "0"}, &out), 2);
  EXPECT_NE(out.find("--yaw-steps"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"oracle", "--world", "atlantis", "--worlds", SAVE_WORLDS_DIR}, &out), 1);
  EXPECT_NE(out.find("no world 'atlantis'"), std::string::npos) << out;
}

/* `save explore --world FILE.world`: a Gazebo world by its path, its directory the world
   directory; `save world` shows and converts it. */
TEST(ExploreCliUsageTest, AGazeboWorldRunsByItsPathAndConverts) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("explore_sdf_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string world = std::string(SAVE_TEST_DATA_DIR) + "/sdf/small_room.world";
  std::string out;
  ASSERT_EQ(RunSave({"explore", "--world", world, "--out", (dir / "run").string(), "--max-steps", "3", "--no-oracle"}, &out), 0) << out;
  const std::string summary = ReadAll(dir / "run" / "summary.json");
  EXPECT_EQ(JsonValue(summary, "world"), "small_room");
  EXPECT_EQ(JsonValue(summary, "objects_total"), "5");
  // A path and --worlds contradict each other; a path must exist.
  EXPECT_EQ(RunSave({"explore", "--world", world, "--worlds", SAVE_WORLDS_DIR, "--out", (dir / "x").string()}, &out), 2);
  EXPECT_NE(out.find("drop --worlds"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", (dir / "none.world").string(), "--out", (dir / "x").string()}, &out), 2);
  EXPECT_NE(out.find("--world: no such file"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"explore", "--world", world, "--out", (dir / "x").string(), "--model-path", (dir / "nowhere").string()}, &out), 2);
  EXPECT_NE(out.find("--model-path: "), std::string::npos) << out;

  ASSERT_EQ(RunSave({"world", "show", world}, &out), 0) << out;
  EXPECT_NE(out.find("5 objects in a building"), std::string::npos) << out;
  EXPECT_NE(out.find("1\ttable_1\ttable\t"), std::string::npos) << out;
  EXPECT_NE(out.find("note: left out model 'rug'"), std::string::npos) << out;
  const std::string yaml = (dir / "small.yaml").string();
  ASSERT_EQ(RunSave({"world", "convert", world, yaml}, &out), 0) << out;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "small_models" / "crate.yaml"));
  ASSERT_EQ(RunSave({"world", "show", yaml}, &out), 0) << out;
  EXPECT_NE(out.find("world small"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"world", "convert", world, yaml}, &out), 1);
  EXPECT_NE(out.find("exists (--force replaces it)"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"world", "convert", world, yaml, "--force"}, &out), 0) << out;
  EXPECT_EQ(RunSave({"world", "convert", yaml, (dir / "again.yaml").string()}, &out), 2);
  EXPECT_NE(out.find("convert reads a Gazebo world"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"world", "paint", world}, &out), 2);
  EXPECT_NE(out.find("unknown subcommand 'paint'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"world", "show", (dir / "none.world").string()}, &out), 1);
  EXPECT_NE(out.find("no such world file"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

class ExploreCliTest : public testing::TwoServersTest {};

/* One oracle cache for the tests of this file, in whichever process they run: entries are
   written atomically and are the same whoever computes them. Outside the process's scratch
   directory (TempDir(), removed at its end) on purpose: it is what the processes share,
   a few small files that later runs reuse. */
std::string TestOracleCache() {
  return (std::filesystem::temp_directory_path() / "save_test_oracle_cache").string();
}

TEST(ExploreCliUsageTest, ABudgetStopsTheEpisodeOnTime) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("explore_budget_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string out;
  ASSERT_EQ(RunSave({"explore", "--world", "unit_room", "--out", dir.string(), "--worlds", SAVE_WORLDS_DIR, "--budget-sim-s",
                     "25", "--no-oracle"},
                    &out),
            0)
      << out;
  const std::string summary = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonValue(summary, "end_reason"), "DONE_REASON_BUDGET_EXHAUSTED") << summary;
  EXPECT_LE(std::stod(JsonValue(summary, "sim_time_s")), 25.0 + 0.05);   // cut in the middle of a path
  EXPECT_GE(std::stod(JsonValue(summary, "sim_time_s")), 25.0 - 0.1);
  EXPECT_EQ(JsonValue(summary, "ori_achievable"), "null");   // --no-oracle
  EXPECT_EQ(JsonValue(summary, "precision"), "null");        // it needs the world file too
}

/* The CLI runs with its own servers; the fixture's simulator provides the ground truth
   to recompute ORI from map.ot independently of client/metrics. */
TEST_F(ExploreCliTest, AnSaveEpisodeInUnitRoomDetectsEveryObjectAndEndsDone) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("explore_unit_room_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string out;
  ASSERT_EQ(RunSave({"explore", "--world", "unit_room", "--strategy", "s-ave", "--out", dir.string(), "--worlds",
                     SAVE_WORLDS_DIR, "--oracle-cache", TestOracleCache(), "--plot"},
                    &out),
            0)
      << out;
  const std::string summary = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonValue(summary, "world"), "unit_room");
  EXPECT_NE(out.find("plot: "), std::string::npos) << out;
  EXPECT_EQ(ReadAll(dir / "ori_unit_room.png").substr(1, 3), "PNG");
  EXPECT_EQ(JsonValue(summary, "strategy"), "s-ave");
  EXPECT_EQ(JsonValue(summary, "objects_total"), "3");
  EXPECT_EQ(JsonValue(summary, "objects_detected"), "3");   // the partition's box through the frontier fallback
  EXPECT_DOUBLE_EQ(std::stod(JsonValue(summary, "oni")), 1.0);
  // Measured 0.546 on this machine: the three objects' floor faces and hidden sides are
  // never seen, so 1 is out of reach; 0.4 leaves room for noise, not for a broken map.
  EXPECT_GE(std::stod(JsonValue(summary, "ori")), 0.4) << summary;
  EXPECT_GE(std::stoi(JsonValue(summary, "views_reached")), 2);
  const std::string reason = JsonValue(summary, "end_reason");
  EXPECT_TRUE(reason == "DONE_REASON_NO_REACHABLE_FRONTIER" || reason == "DONE_REASON_ALL_OBJECTS_PROCESSED_AND_NO_FRONTIER")
      << reason;

  // The timeline: one row after the look-around and one per step; sim time grows, ORI grows
  // over the episode (a later ray may carve a voxel free again, so not at every step).
  std::istringstream timeline(ReadAll(dir / "timeline.csv"));
  std::string line;
  std::getline(timeline, line);
  EXPECT_EQ(line, "sim_time_s,wall_time_s,ori,oni,objects_detected,views_reached,path_length_m,ori_achievable");
  double last_time = -1.0, first_ori = -1.0, last_ori = 0.0;
  int rows = 0;
  while (std::getline(timeline, line)) {
    double t = 0, wall = 0, ori = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &wall, &ori), 3) << line;
    EXPECT_GE(t, last_time);
    if (first_ori < 0) first_ori = ori;
    last_time = t;
    last_ori = ori;
    ++rows;
  }
  EXPECT_GE(rows, 3);
  EXPECT_GT(last_ori, first_ori + 0.1);   // measured 0.22 after the look-around, 0.546 at the end

  // map.ot is a full OctoMap file octomap itself reads.
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read((dir / "map.ot").string()));
  ASSERT_NE(read, nullptr);
  EXPECT_EQ(read->getTreeType(), "OcTree");
  auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
  ASSERT_NE(tree, nullptr);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.05);
  // ORI again, by hand: the share of each object's ground-truth keys octomap holds
  // occupied in map.ot, averaged over the three objects.
  LoadWorld("unit_room");
  v1::GetGroundTruthRequest truth_request;
  truth_request.set_resolution_m(0.05);
  truth_request.set_include_keys(true);
  v1::GetGroundTruthResponse truth;
  ASSERT_TRUE(sim_stub_->GetGroundTruth(Context().get(), truth_request, &truth).ok());
  ASSERT_EQ(truth.objects_size(), 3);
  double sum = 0.0;
  for (const v1::ObjectTruth& o : truth.objects()) {
    const std::string& k = o.keys();
    ASSERT_EQ(k.size(), o.voxel_count() * 6);
    size_t seen = 0;
    for (size_t i = 0; i < k.size() / 6; ++i) {
      const VoxelKey key = PackedKeyAt(k, i);
      const octomap::OcTreeNode* n = tree->search(octomap::OcTreeKey(key.x, key.y, key.z));
      seen += n != nullptr && tree->isNodeOccupied(n);
    }
    sum += double(seen) / double(o.voxel_count());
  }
  EXPECT_NEAR(sum / 3.0, std::stod(JsonValue(summary, "ori")), 1e-5);
  EXPECT_NEAR(last_ori, std::stod(JsonValue(summary, "ori")), 1e-5);   // the timeline ends where the summary does

  // Against the oracle: the visible voxels are a subset of the truth, so the index is at
  // least ORI (measured 0.788 against 0.546). Every voxel the robot perceived lies in the
  // oracle's visible set (measured: all of them) — the oracle misses nothing it saw.
  const double achievable = std::stod(JsonValue(summary, "ori_achievable"));
  EXPECT_GE(achievable, std::stod(JsonValue(summary, "ori")));
  EXPECT_LE(achievable, 1.0);
  // Every occupied voxel of a noise-free map lies on a surface of the world, floor and
  // walls included (the simulator's poses are exact): precision is exactly 1.
  EXPECT_EQ(JsonValue(summary, "precision"), "1");
  EXPECT_GT(std::stoull(JsonValue(summary, "occupied_voxels")), 1000u);
  EXPECT_EQ(JsonValue(summary, "near_surface_voxels"), JsonValue(summary, "occupied_voxels"));
  std::istringstream objects(ReadAll(dir / "objects.csv"));
  std::getline(objects, line);
  EXPECT_EQ(line, "instance_id,name,class,truth_voxels,perceived_voxels,reconstruction,visible_voxels,perceived_visible,"
                  "visible_free,achievable_reconstruction,detected,processed_reason");
  uint64_t perceived_all = 0, perceived_visible_all = 0;
  std::vector<double> reconstructions;
  int object_rows = 0;
  while (std::getline(objects, line)) {
    char name[64] = {}, cls[64] = {};
    unsigned id = 0;
    unsigned long long truth_n = 0, perceived = 0, visible = 0, perceived_visible = 0, visible_free = 0;
    double rec = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%u,%63[^,],%63[^,],%llu,%llu,%lf,%llu,%llu,%llu", &id, name, cls, &truth_n,
                          &perceived, &rec, &visible, &perceived_visible, &visible_free),
              9)
        << line;
    EXPECT_LE(visible, truth_n);
    EXPECT_LE(perceived_visible, perceived);
    EXPECT_LE(perceived_visible + visible_free, visible);   // a voxel is occupied, free or unknown
    reconstructions.push_back(rec);
    perceived_all += perceived;
    perceived_visible_all += perceived_visible;
    ++object_rows;
  }
  EXPECT_EQ(object_rows, 3);
  // decisions.csv: a row per goal driven to, each naming its kind and outcome.
  std::istringstream decisions(ReadAll(dir / "decisions.csv"));
  std::getline(decisions, line);
  EXPECT_EQ(line.rfind("sim_time_s,goal_kind,target_instance_id,target_class,", 0), 0u) << line;
  const std::vector<std::string> header = client::CsvSplit(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? size_t{0} : static_cast<size_t>(it - header.begin());
  };
  const size_t gain_col = column("gain_ms"), reach_col = column("reachability_ms"), total_col = column("total_ms"),
               outcome_col = column("outcome"), detail_col = column("outcome_detail");
  ASSERT_TRUE(gain_col && reach_col && total_col && outcome_col && detail_col) << line;
  EXPECT_EQ(detail_col, header.size() - 1);
  int decision_rows = 0, object_views_reached = 0, frontier_goals_reached = 0;
  while (std::getline(decisions, line)) {
    EXPECT_TRUE(line.find(",GOAL_KIND_") != std::string::npos && line.find(",MOTION_OUTCOME_") != std::string::npos) << line;
    const std::vector<std::string> f = client::CsvSplit(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    // The planner's own milliseconds: the parts fit in the whole and every call took some time.
    const double gain = std::stod(f[gain_col]), reach = std::stod(f[reach_col]), total = std::stod(f[total_col]);
    EXPECT_GT(total, 0.0) << line;
    EXPECT_GE(gain, 0.0) << line;
    EXPECT_GE(reach, 0.0) << line;
    EXPECT_LE(gain + reach, total * 1.001 + 0.01) << line;
    // A goal reached needs no words; anything else says what happened.
    EXPECT_EQ(f[outcome_col] == "MOTION_OUTCOME_REACHED", f[detail_col].empty()) << line;
    if (f[outcome_col] == "MOTION_OUTCOME_REACHED") {
      ++(line.find(",GOAL_KIND_FRONTIER,") != std::string::npos ? frontier_goals_reached : object_views_reached);
    }
    ++decision_rows;
  }
  EXPECT_EQ(decision_rows, std::stoi(JsonValue(summary, "views_reached")) + std::stoi(JsonValue(summary, "views_failed")));
  EXPECT_GE(double(perceived_visible_all), 0.98 * double(perceived_all));
  // map.png and the layers it was drawn from: every object column carries its object's
  // reconstruction from objects.csv, an arrow per view reached, a path from the spawn.
  EXPECT_EQ(ReadAll(dir / "map.png").substr(1, 3), "PNG");
  const auto data_lines = [&](const char* file) {
    std::vector<std::vector<double>> data;
    std::istringstream in(ReadAll(dir / "map" / file));
    std::string row;
    while (std::getline(in, row)) {
      if (row.empty() || row[0] == '#') continue;
      std::istringstream fields(row);
      std::vector<double> v;
      for (double x; fields >> x;) v.push_back(x);
      data.push_back(v);
    }
    return data;
  };
  const auto objects_dat = data_lines("objects.dat");
  EXPECT_GT(objects_dat.size(), 100u);
  std::set<double> drawn;
  for (const auto& r : objects_dat) {
    ASSERT_EQ(r.size(), 3u);
    drawn.insert(r[2]);
    EXPECT_TRUE(std::any_of(reconstructions.begin(), reconstructions.end(), [&](double x) { return std::abs(x - r[2]) < 1e-6; }))
        << r[2];
  }
  EXPECT_EQ(drawn.size(), 3u);   // three objects, three different shares
  EXPECT_EQ(data_lines("object_views.dat").size(), size_t(object_views_reached));
  EXPECT_EQ(data_lines("frontier_goals.dat").size(), size_t(frontier_goals_reached));
  const auto path = data_lines("path.dat");
  ASSERT_FALSE(path.empty());
  EXPECT_NEAR(path[0][0], 0.0, 0.05);   // unit_room's spawn
  EXPECT_NEAR(path[0][1], 0.0, 0.05);
  EXPECT_GT(data_lines("walls.dat").size(), 100u);   // the room's four walls
  EXPECT_NE(ReadAll(dir / "map" / "map.gp").find("'map/objects.dat'"), std::string::npos);
}

TEST(BenchmarkCliTest, RunsTheMatrixInParallelAndWritesResultsSummaryAndFigures) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("bench_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string out;
  // A human run first, for --human.
  ASSERT_EQ(RunSave({"teleop", "--world", "unit_room", "--out", (dir / "human" / "drive1").string(), "--worlds", SAVE_WORLDS_DIR,
                     "--oracle-cache", TestOracleCache(), "--script", "a:4,q"},
                    &out),
            0)
      << out;
  ASSERT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--strategies", "s-ave,frontier", "--max-steps", "2", "--jobs", "2",
                     "--out", dir.string(), "--worlds-dir", SAVE_WORLDS_DIR, "--oracle-cache", TestOracleCache(), "--human",
                     (dir / "human").string()},
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("ran 2 of 2 episodes"), std::string::npos) << out;
  EXPECT_NE(out.find("human runs from"), std::string::npos) << out;
  EXPECT_NE(out.find("| unit_room |"), std::string::npos) << out;   // the final-ORI table on the terminal
  // results.csv: a row per episode, each with its ORI, ORI achievable and end reason.
  std::istringstream csv(ReadAll(dir / "results.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.rfind("unit_room,human,,1,", 0) == 0) {
      EXPECT_NE(line.find("QUIT"), std::string::npos) << line;
      continue;
    }
    EXPECT_TRUE(line.rfind("unit_room,s-ave,,1,", 0) == 0 || line.rfind("unit_room,frontier,,1,", 0) == 0) << line;
    EXPECT_NE(line.find("MAX_STEPS"), std::string::npos) << line;
    // Every value there, ori_achievable included; only params is empty (no grid).
    const std::vector<std::string> fields = client::CsvSplit(line);
    for (size_t i = 0; i < fields.size(); ++i) EXPECT_TRUE(i == 2 || !fields[i].empty()) << i << ": " << line;
  }
  EXPECT_EQ(rows, 3);
  const std::string summary = ReadAll(dir / "summary.md");
  EXPECT_NE(summary.find("## unit_room"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| S-AvE | 1 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| FE | 1 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| Human | 1 |"), std::string::npos) << summary;
  EXPECT_NE(ReadAll(dir / "plots/ori_unit_room.gp").find("title 'Human'"), std::string::npos);
  // The world's bound as a dashed line, and a link to each episode's map.png.
  EXPECT_NE(ReadAll(dir / "plots/ori_unit_room.gp").find("every visible voxel"), std::string::npos);
  EXPECT_NE(summary.find("[S-AvE r1](runs/unit_room/s-ave/r1/map.png)"), std::string::npos) << summary;
  EXPECT_EQ(ReadAll(dir / "runs/unit_room/s-ave/r1/map.png").substr(1, 3), "PNG");
  // gnuplot drew the figures: PNG files.
  for (const char* png : {"ori_unit_room.png", "overview.png"}) {
    const std::string bytes = ReadAll(dir / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  // Each episode is a full explore directory.
  EXPECT_TRUE(std::filesystem::exists(dir / "runs/unit_room/frontier/r1/timeline.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs/unit_room/s-ave/r1/map.ot"));
  std::filesystem::remove_all(dir);
}

/* The columns of results.csv that must agree between two runs of one matrix: all but the
   wall time, the speed and the directory. Rows keyed by world, strategy, params, repeat. */
std::map<std::string, std::vector<std::string>> ComparableResults(const std::filesystem::path& csv_path) {
  std::istringstream csv(ReadAll(csv_path));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = client::CsvSplit(line);
  std::map<std::string, std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = client::CsvSplit(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    std::vector<std::string> kept;
    for (size_t i = 4; i < f.size() && i < header.size(); ++i) {
      if (header[i] != "wall_time_s" && header[i] != "speed" && header[i] != "dir") kept.push_back(header[i] + "=" + f[i]);
    }
    rows[f[0] + "," + f[1] + "," + f[2] + "," + f[3]] = kept;
  }
  return rows;
}

TEST(BenchmarkCliTest, ASlurmSweepRunTaskByTaskCollectsToTheLocalRunsResults) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("sweep_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::vector<std::string> matrix = {"--worlds", "unit_room", "--strategies", "s-ave", "--grid", "max-steps=1,2",
                                           "--worlds-dir", SAVE_WORLDS_DIR};
  const auto with = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "benchmark");
    args.insert(args.end(), matrix.begin(), matrix.end());
    return args;
  };
  std::string out;
  // The same matrix run here, with the project's oracle cache.
  std::vector<std::string> local = with({"--out", (dir / "local").string(), "--jobs", "2", "--no-plots"});
  local.insert(local.end(), {"--oracle-cache", TestOracleCache()});
  ASSERT_EQ(RunSave(local, &out), 0) << out;
  EXPECT_NE(out.find("ran 2 of 2 episodes"), std::string::npos) << out;

  // Emitted: the sweep file, the job array, and the oracle copied into the sweep's own cache.
  const std::filesystem::path sweep = dir / "sweep";
  ASSERT_EQ(RunSave(with({"--out", sweep.string(), "--emit", "slurm", "--parallel", "2", "--time-limit", "00:10:00",
                          "--oracle-cache", TestOracleCache()}),
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("sweep of 2 episodes"), std::string::npos) << out;
  const std::string script = ReadAll(sweep / "sweep.sbatch");
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u) << script;
  EXPECT_NE(script.find("#SBATCH --array=0-1%2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --time=00:10:00\n"), std::string::npos) << script;
  EXPECT_NE(script.find("benchmark --task '" + sweep.string() + "'\n"), std::string::npos) << script;
  EXPECT_TRUE(std::filesystem::is_directory(sweep / "logs"));
  int oracle_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(sweep / "oracle")) oracle_files += entry.is_regular_file();
  EXPECT_EQ(oracle_files, 1);   // unit_room's, once for both tasks
  EXPECT_FALSE(std::filesystem::exists(sweep / "runs"));   // nothing ran

  // Task 1 alone: collect names task 0 as missing, with the command that reruns it.
  ASSERT_EQ(RunSave({"benchmark", "--task", sweep.string(), "--index", "1"}, &out), 0) << out;
  // A task starts no planner to ask for labels: its log names the strategy as the sweep does.
  EXPECT_NE(out.find("episode 1 of 2: unit_room s-ave max-steps=2 r1"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--collect", sweep.string(), "--no-plots"}, &out), 1) << out;
  EXPECT_NE(out.find("collected 1 of 2 episodes"), std::string::npos) << out;
  EXPECT_NE(out.find("episode 0 unit_room S-AvE max-steps=1 r1: FAILED (not run"), std::string::npos) << out;
  EXPECT_NE(out.find("missing or failed: 1 (indices 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("sbatch --array=0 " + sweep.string() + "/sweep.sbatch"), std::string::npos) << out;

  // Task 0 too: the collected results are the local run's, episode by episode.
  ASSERT_EQ(RunSave({"benchmark", "--task", sweep.string(), "--index", "0"}, &out), 0) << out;
  ASSERT_EQ(RunSave({"benchmark", "--collect", sweep.string(), "--no-plots"}, &out), 0) << out;
  EXPECT_NE(out.find("collected 2 of 2 episodes"), std::string::npos) << out;
  const auto local_rows = ComparableResults(dir / "local" / "results.csv");
  const auto sweep_rows = ComparableResults(sweep / "results.csv");
  ASSERT_EQ(local_rows.size(), 2u);
  EXPECT_EQ(local_rows.count("unit_room,s-ave,max-steps=1,1"), 1u);
  EXPECT_EQ(local_rows, sweep_rows);
  // Each episode ran its own grid point: it stopped after its own number of decisions.
  for (const int steps : {1, 2}) {
    const auto& row = sweep_rows.at("unit_room,s-ave,max-steps=" + std::to_string(steps) + ",1");
    int views = 0;
    std::string end;
    for (const std::string& kv : row) {
      if (kv.rfind("views_reached=", 0) == 0 || kv.rfind("views_failed=", 0) == 0) views += std::stoi(kv.substr(kv.find('=') + 1));
      if (kv.rfind("end_reason=", 0) == 0) end = kv;
    }
    EXPECT_EQ(views, steps);
    EXPECT_NE(end.find("MAX_STEPS"), std::string::npos) << end;
  }
  const std::string summary = ReadAll(sweep / "summary.md");
  EXPECT_NE(summary.find("| S-AvE max-steps=1 | 1 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| S-AvE max-steps=2 | 1 |"), std::string::npos) << summary;

  // A local run's directory can be collected again, and a task of it rerun alone.
  EXPECT_EQ(RunSave({"benchmark", "--collect", (dir / "local").string(), "--no-plots"}, &out), 0) << out;
  ASSERT_EQ(RunSave({"benchmark", "--task", (dir / "local").string(), "--index", "0"}, &out), 0) << out;
  EXPECT_EQ(RunSave({"benchmark", "--collect", (dir / "local").string(), "--no-plots"}, &out), 0) << out;
  EXPECT_EQ(ComparableResults(dir / "local" / "results.csv"), local_rows);
  // A sweep is emitted into a directory of its own: earlier episodes there would pass for its.
  EXPECT_EQ(RunSave(with({"--out", (dir / "local").string(), "--emit", "slurm", "--oracle-cache", TestOracleCache()}), &out), 1);
  EXPECT_NE(out.find("runs exists"), std::string::npos) << out;

  // Bad uses: an index out of range, none at all, matrix flags beside --task, an edited sweep file.
  EXPECT_EQ(RunSave({"benchmark", "--task", sweep.string(), "--index", "2"}, &out), 2);
  EXPECT_NE(out.find("index 2 is not in [0, 2)"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--task", sweep.string()}, &out), 2);
  EXPECT_NE(out.find("$SLURM_ARRAY_TASK_ID"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--task", sweep.string(), "--worlds", "prof_office"}, &out), 2);
  EXPECT_NE(out.find("--worlds does not go with --task"), std::string::npos) << out;
  std::string text = ReadAll(sweep / "sweep.tsv");
  text.replace(text.find("max-steps=2\t1"), 13, "max-steps=3\t1");
  std::ofstream(sweep / "sweep.tsv", std::ios::trunc) << text;
  EXPECT_EQ(RunSave({"benchmark", "--collect", sweep.string()}, &out), 2);
  EXPECT_NE(out.find("sweep.tsv:"), std::string::npos) << out;
  EXPECT_NE(out.find("does not match the settings"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

TEST(BenchmarkCliTest, EmitsAKubernetesIndexedJobOfTheMatrix) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("k8s_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string out;
  ASSERT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--strategies", "s-ave,ave,frontier", "--repeats", "2",
                     "--oracle-cache", TestOracleCache(), "--out", dir.string(), "--emit", "kubernetes", "--image",
                     "registry.lab/save:1.0", "--task-cpus", "2", "--task-mem-mib", "1536"},
                    &out),
            0)
      << out;
  const std::string job = ReadAll(dir / "sweep-job.yaml");
  for (const char* want : {"kind: Job\n", "  completionMode: Indexed\n", "  completions: 6\n", "  parallelism: 2\n",
                           "image: \"registry.lab/save:1.0\"", "args: [\"benchmark\", \"--task\", \"/sweep\"]",
                           "cpu: \"2\"", "memory: 1536Mi", "readOnlyRootFilesystem: true", "claimName: save-sweep"}) {
    EXPECT_NE(job.find(want), std::string::npos) << want << "\n" << job;
  }
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--emit", "lsf"}, &out), 2);
  EXPECT_NE(out.find("--emit must be 'slurm' or 'kubernetes'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--grid", "camera-width=10"}, &out), 2);
  EXPECT_NE(out.find("--camera-width must be an integer in [64, 1920], got '10'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--grid", "camera-width=320",
                     "--camera-width", "640"},
                    &out),
            2);
  EXPECT_NE(out.find("--camera-width is given both as a flag and in --grid"), std::string::npos) << out;
  // The pods cannot see this machine's directories, and job flags go with their job file.
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--emit", "kubernetes", "--worlds-dir",
                     SAVE_WORLDS_DIR},
                    &out),
            2);
  EXPECT_NE(out.find("--worlds-dir does not go with --emit kubernetes"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--image", "x"}, &out), 2);
  EXPECT_NE(out.find("--image goes with --emit kubernetes"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--emit", "slurm", "--volume-claim", "x"},
                    &out),
            2);
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room", "--out", dir.string(), "--depth-noise-m", "-1"}, &out), 2);
  EXPECT_NE(out.find("--depth-noise-m must be a number in [0, 0.5]"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

TEST(BenchmarkCliTest, ArgumentErrorsExitTwoNamingTheFlag) {
  std::string out;
  EXPECT_EQ(RunSave({"benchmark", "--worlds", "unit_room"}, &out), 2);
  EXPECT_NE(out.find("--out is required"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--out", "/tmp/x", "--strategies", "s-ave,greedy"}, &out), 2);
  EXPECT_NE(out.find("unknown strategy 'greedy'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--out", "/tmp/x", "--worlds", "unit_room,unit_room"}, &out), 2);
  EXPECT_NE(out.find("--worlds names 'unit_room' twice"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--out", "/tmp/x", "--jobs", "0"}, &out), 2);
  EXPECT_NE(out.find("--jobs"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"benchmark", "--help"}, &out), 0);
  EXPECT_NE(out.find("results.csv"), std::string::npos) << out;
}

/* The Human baseline driven by a script through the real servers: a turn on the spot to
   look around, then forward into the room. */
TEST(TeleopCliTest, AScriptedDriveIntegratesCapturesAndWritesAHumanEpisode) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("teleop_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string out;
  ASSERT_EQ(RunSave({"teleop", "--world", "unit_room", "--out", dir.string(), "--worlds", SAVE_WORLDS_DIR, "--oracle-cache",
                     TestOracleCache(), "--script", "a:12,stop:1,w:6,q"},
                    &out),
            0)
      << out;
  const std::string summary = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonValue(summary, "strategy"), "human");
  EXPECT_EQ(JsonValue(summary, "end_reason"), "QUIT");
  // 12 + 1 + 6 s of script in 0.5 s ticks: the clock ends at 19 s.
  EXPECT_NEAR(std::stod(JsonValue(summary, "sim_time_s")), 19.0, 1e-6);
  // Forward for 6 s in 12 commands of 0.5 s, each ramping to 0.12 m/s at 1 m/s^2 and down:
  // 0.12 * (0.5 - 0.12) = 0.0456 m each, 0.5472 m.
  const double path = std::stod(JsonValue(summary, "path_length_m"));
  EXPECT_NEAR(path, 0.5472, 1e-3);
  // The turn sees the table and the chair (the box hides behind the partition): measured
  // ORI 0.369, ONI 2/3.
  EXPECT_GT(std::stod(JsonValue(summary, "ori")), 0.25);
  EXPECT_EQ(JsonValue(summary, "objects_detected"), "2");
  EXPECT_NE(JsonValue(summary, "ori_achievable"), "null");
  EXPECT_EQ(JsonValue(summary, "views_reached"), "0");
  // A row per captured second: the timeline grows with the drive.
  std::istringstream timeline(ReadAll(dir / "timeline.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(timeline, line)) ++rows;
  EXPECT_GE(rows, 19);
  EXPECT_TRUE(std::filesystem::exists(dir / "map.ot"));
  // Usage: the keyboard needs a terminal; a bad script names the key.
  EXPECT_EQ(RunSave({"teleop", "--world", "unit_room", "--script", "w:1,jump"}, &out), 2);
  EXPECT_NE(out.find("unknown key 'jump'"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"teleop", "--world", "unit_room"}, &out), 2);
  EXPECT_NE(out.find("needs a terminal"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"teleop"}, &out), 2);
  EXPECT_NE(out.find("--world is required"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

/* The keyboard path: save teleop on a pseudo-terminal, keys typed into it. */
TEST(TeleopCliTest, KeysTypedOnATerminalDriveAndQQuits) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("teleop_tty_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out_dir = dir.string(), cache = TestOracleCache();
    ::execl(SAVE_CLI_BIN, SAVE_CLI_BIN, "teleop", "--world", "unit_room", "--out", out_dir.c_str(), "--worlds", SAVE_WORLDS_DIR,
            "--oracle-cache", cache.c_str(), "--speedup", "10", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Whatever fails below, the child does not outlive the test.
  struct KillOnExit {
    pid_t pid;
    ~KillOnExit() {
      if (pid > 0 && ::kill(pid, 0) == 0) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
      }
    }
  } guard{pid};
  // Read what it prints until it asks for keys, then turn left (an arrow), speed down, quit.
  std::string screen;
  const auto read_until = [&](const std::string& text, int seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    char buffer[4096];
    while (screen.find(text) == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      pollfd fd{master, POLLIN, 0};
      if (::poll(&fd, 1, 100) > 0) {
        const ssize_t n = ::read(master, buffer, sizeof buffer);
        if (n <= 0) break;
        screen.append(buffer, static_cast<size_t>(n));
      }
    }
    return screen.find(text) != std::string::npos;
  };
  ASSERT_TRUE(read_until("q quits", 120)) << screen;
  ASSERT_EQ(::write(master, "\033[D-", 4), 4);   // left arrow, slower
  ASSERT_TRUE(read_until("w 0.75 rad/s", 30)) << screen;   // turning at 75 % of 1 rad/s
  ASSERT_EQ(::write(master, "q", 1), 1);
  read_until("files:", 30);
  int status = 0;
  for (int i = 0; i < 300 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(WIFEXITED(status) || WIFSIGNALED(status)) << "save teleop did not end: " << screen;
  guard.pid = -1;
  ::close(master);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << screen;
  const std::string summary = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonValue(summary, "strategy"), "human");
  EXPECT_EQ(JsonValue(summary, "end_reason"), "QUIT");
  std::filesystem::remove_all(dir);
}

class NbvCliTest : public testing::TwoServersTest {};

TEST_F(NbvCliTest, PrintsADecisionOfARunningPlannerAndFailsClearly) {
  LoadWorld("unit_room");
  CreateSession("robot");
  std::string out;
  // An empty map: nothing seen, no frontier.
  ASSERT_EQ(RunSave({"nbv", "--planner", planner_->address(), "--session", "robot", "--pose", "0,0,0"}, &out), 0) << out;
  EXPECT_NE(out.find("DONE DONE_REASON_ALL_OBJECTS_PROCESSED_AND_NO_FRONTIER"), std::string::npos) << out;
  // After one capture the robot sees objects: a goal with its candidates and path.
  std::vector<v1::CaptureResponse> capture;
  ASSERT_TRUE(client::TakeCapture(*sim_stub_, &capture).ok());
  v1::IntegrateScanResponse integrated;
  ASSERT_TRUE(client::IntegrateCapture(*planner_stub_, "robot", capture, &integrated).ok());
  ASSERT_EQ(RunSave({"nbv", "--planner", planner_->address(), "--session", "robot", "--pose", "0,0,0", "--strategy", "ave"},
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("decision 1 (ave): GOAL_KIND_"), std::string::npos) << out;
  EXPECT_NE(out.find("path "), std::string::npos) << out;
  EXPECT_NE(out.find("timings  candidates"), std::string::npos) << out;
  // The planner's own errors come through with their code; usage errors exit 2.
  EXPECT_EQ(RunSave({"nbv", "--planner", planner_->address(), "--session", "nobody", "--pose", "0,0,0"}, &out), 1);
  EXPECT_NE(out.find("NOT_FOUND: field 'session_id'"), std::string::npos) << out;   // NOT_FOUND
  EXPECT_NE(out.find("session_id"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"nbv", "--session", "robot", "--pose", "0,0"}, &out), 2);
  EXPECT_NE(out.find("--pose must be X,Y,YAW"), std::string::npos) << out;
  EXPECT_EQ(RunSave({"nbv", "--pose", "0,0,0"}, &out), 2);
  EXPECT_NE(out.find("--session is required"), std::string::npos) << out;
}

}  // namespace
}  // namespace save
