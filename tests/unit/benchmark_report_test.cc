// What `save benchmark` writes from finished episodes: summaries read back, results.csv,
// summary.md and the gnuplot scripts, on hand-made episode directories.
#include "client/benchmark.h"
#include "client/csv.h"
#include "client/episode_map.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace save::client {
namespace {

class BenchmarkReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The built-in planner's labels, as `save benchmark` takes them from its listing.
    SetStrategyLabels({{"s-ave", "S-AvE"}, {"ave", "AVE"}, {"frontier", "FE"}});
    dir_ = std::filesystem::path(::testing::TempDir()) / ("bench_report_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /* An episode directory with a summary of the given final ORI and times. */
  RunRecord Episode(const std::string& world, const std::string& strategy, int repeat, double ori, double sim, double wall) {
    RunRecord r;
    r.world = world;
    r.strategy = strategy;
    r.repeat = repeat;
    r.dir = (dir_ / "runs" / world / strategy / ("r" + std::to_string(repeat))).string();
    std::filesystem::create_directories(r.dir);
    std::ofstream(r.dir + "/summary.json") << "{\n  \"world\": \"" << world << "\",\n  \"strategy\": \"" << strategy
                                           << "\",\n  \"ori\": " << ori << ",\n  \"oni\": 1,\n  \"ori_achievable\": null,\n"
                                           << "  \"sim_time_s\": " << sim << ",\n  \"wall_time_s\": " << wall
                                           << ",\n  \"views_reached\": 4,\n  \"end_reason\": \"DONE_REASON_X\",\n"
                                           << "  \"end_detail\": \"a \\\"quoted\\\", detail\"\n}\n";
    LoadRun(&r);
    return r;
  }

  std::string Read(const std::string& name) {
    std::ifstream in(dir_ / name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::filesystem::path dir_;
};

TEST_F(BenchmarkReportTest, SummariesReadBackWithStringsNumbersAndNull) {
  const RunRecord r = Episode("w", "s-ave", 1, 0.5, 100, 5);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.summary.at("world"), "w");
  EXPECT_EQ(r.summary.at("end_detail"), "a \"quoted\", detail");
  EXPECT_DOUBLE_EQ(r.Number("ori"), 0.5);
  EXPECT_DOUBLE_EQ(r.Number("ori_achievable", -7.0), -7.0);   // null -> the fallback
  std::map<std::string, std::string> fields;
  std::string error;
  std::ofstream(dir_ / "bad.json") << "{\"a\": 1,";
  EXPECT_FALSE(ReadFlatJson((dir_ / "bad.json").string(), &fields, &error));
  EXPECT_NE(error.find("bad.json"), std::string::npos) << error;
  EXPECT_FALSE(ReadFlatJson((dir_ / "missing.json").string(), &fields, &error));
}

TEST_F(BenchmarkReportTest, ResultsAndSummaryAverageRepeatsAndNameTheBest) {
  // Two S-AvE repeats (0.5 and 0.7: mean 0.600, range 0.500-0.700) against one AVE run
  // (0.65) in w1; in w2 only AVE ran. Speeds 100 / 5 = 20x and 100 / 4 = 25x: the slowest
  // is shown.
  std::vector<RunRecord> runs = {Episode("w1", "s-ave", 1, 0.5, 100, 5), Episode("w1", "s-ave", 2, 0.7, 100, 4),
                                 Episode("w1", "ave", 1, 0.65, 80, 8), Episode("w2", "ave", 1, 0.3, 50, 10)};
  std::string error;
  ASSERT_TRUE(WriteResultsCsv(runs, (dir_ / "results.csv").string(), &error)) << error;
  std::istringstream csv(Read("results.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "world,strategy,params,repeat,ori,ori_achievable,precision,oni,objects_detected,objects_total,sim_time_s,wall_time_s,"
            "views_reached,views_failed,path_length_m,end_reason,speed,dir");
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("w1,s-ave,,1,0.5,,,1,,,100,5,4,,,DONE_REASON_X,20.0,", 0), 0u) << line;
  int rows = 1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 4);

  ASSERT_TRUE(WriteSummaryMarkdown(runs, {"w1", "w2"}, {"s-ave", "ave"}, (dir_ / "summary.md").string(), &error)) << error;
  const std::string md = Read("summary.md");
  EXPECT_NE(md.find("| S-AvE | 2 | 0.600 (0.500–0.700) | – | – | 1.00 | 100 | 4.0 | 4.5 (4.0–5.0) | 20.0x |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| w1 | 0.600 | 0.650 | AVE |"), std::string::npos) << md;
  EXPECT_NE(md.find("| w2 | – | 0.300 | AVE |"), std::string::npos) << md;
}

TEST_F(BenchmarkReportTest, PlotScriptsDrawEveryEpisodeFromItsTimelineColouredByStrategy) {
  std::vector<RunRecord> runs = {Episode("w1", "s-ave", 1, 0.5, 100, 5), Episode("w1", "s-ave", 2, 0.7, 100, 4),
                                 Episode("w1", "frontier", 1, 0.4, 80, 8)};
  std::string bars;
  const std::vector<PlotScript> scripts = PlotScripts(runs, {"w1", "w2"}, {"s-ave", "frontier"}, dir_.string(), &bars);
  ASSERT_EQ(scripts.size(), 2u);   // w1 and the overview; w2 has no episodes
  EXPECT_EQ(scripts[0].output, "ori_w1.png");
  const std::string& w1 = scripts[0].text;
  EXPECT_NE(w1.find("'runs/w1/s-ave/r1/timeline.csv' skip 1 using 1:3 with steps"), std::string::npos) << w1;
  EXPECT_NE(w1.find("'runs/w1/s-ave/r2/timeline.csv' skip 1 using 1:3 with steps lw 2 lc rgb '#1f77b4' notitle"),
            std::string::npos)
      << w1;   // the repeat shares the colour, the strategy is named once
  EXPECT_NE(w1.find("title 'FE'"), std::string::npos) << w1;
  EXPECT_EQ(scripts[1].output, "overview.png");
  EXPECT_EQ(bars, "# world S-AvE FE\nw1 0.6000 0.4000\nw2 NaN NaN\n");
}

TEST(CsvTest, SplitUndoesWhatFieldQuoted) {
  const std::vector<std::string> fields = {"plain", "", "a, b", "say \"hi\"", "stopped before hitting 'desk' (id 3)"};
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + CsvField(fields[i]);
  EXPECT_EQ(line, "plain,,\"a, b\",\"say \"\"hi\"\"\",stopped before hitting 'desk' (id 3)");
  EXPECT_EQ(CsvSplit(line), fields);
  EXPECT_EQ(CsvSplit(""), std::vector<std::string>{""});
  EXPECT_EQ(CsvSplit("1,2,"), (std::vector<std::string>{"1", "2", ""}));
}

TEST(EpisodeComputeThreadsTest, EachEpisodeGetsItsShareOfTheCoresFromOneToTwo) {
  EXPECT_EQ(EpisodeComputeThreads(2, 1), 2);   // alone: both cores
  EXPECT_EQ(EpisodeComputeThreads(2, 2), 1);   // two at once: one each
  EXPECT_EQ(EpisodeComputeThreads(2, 64), 1);
  EXPECT_EQ(EpisodeComputeThreads(8, 2), 2);   // never more than the servers' default
  EXPECT_EQ(EpisodeComputeThreads(0, 1), 1);   // unknown core count
}

TEST_F(BenchmarkReportTest, HumanRunsAreFoundByTheirStrategy) {
  Episode("w1", "human", 1, 0.4, 100, 100);
  Episode("w1", "s-ave", 1, 0.5, 100, 5);   // not a teleop run: ignored
  std::string error;
  const std::vector<RunRecord> human = FindHumanRuns(dir_.string(), &error);
  ASSERT_EQ(human.size(), 1u) << error;
  EXPECT_EQ(human[0].world, "w1");
  EXPECT_EQ(StrategyLabel(human[0].strategy), "Human");
  EXPECT_TRUE(FindHumanRuns((dir_ / "nothing").string(), &error).empty());
  EXPECT_NE(error.find("not a directory"), std::string::npos);
}

/* map.png's layers on a hand-made episode: 5 cm voxels, key 32768 the cell [0, 0.05). */
TEST(EpisodeMapTest, LayersHoldWallsObjectsAndPosesAndTheScriptDrawsOnlyWhatIsThere) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("map_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  EpisodeMap map;
  map.title = "room, s-ave: ORI 0.5";
  const uint16_t k = 32768;
  // Occupied: a floor voxel (left out), a wall voxel at column (+10, 0), and a voxel in the
  // object's column (drawn as the object, not as wall).
  map.occupied = {{k, k, k}, {uint16_t(k + 10), k, uint16_t(k + 3)}, {uint16_t(k + 2), uint16_t(k + 2), uint16_t(k + 5)}};
  // The object: two voxels in one column (one square) and one beside it; 0.25 reconstructed.
  map.objects = {{0.25, {{uint16_t(k + 2), uint16_t(k + 2), uint16_t(k + 1)},
                                        {uint16_t(k + 2), uint16_t(k + 2), uint16_t(k + 5)},
                                        {uint16_t(k + 3), uint16_t(k + 2), uint16_t(k + 1)}}}};
  map.trajectory = {{0, 0, 0}, {1, 0, 0}};
  map.object_views = {{1, 0, 1.5}};
  // Two candidates at one spot (two decisions of one object), one elsewhere.
  map.unreachable = {{3, 3, 0}, {3.001, 3.002, 1}, {-1, 2, 0}};
  map.frontiers_left = {{0.5, 0.5, 12, "no robot fits"}};
  std::string error;
  ASSERT_TRUE(WriteEpisodeMap(map, dir.string(), &error)) << error;
  const auto read = [&](const char* file) {
    std::ifstream in(dir / "map" / file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  EXPECT_EQ(read("walls.dat"), "# x y\n0.525 0.025\n");
  EXPECT_EQ(read("objects.dat"), "# x y reconstruction\n0.125 0.125 0.25\n0.175 0.125 0.25\n");
  EXPECT_EQ(read("unreachable.dat"), "# x y yaw\n3 3 0\n-1 2 0\n");
  EXPECT_EQ(read("frontiers.dat"), "# x y cells why\n0.5 0.5 12 \"no robot fits\"\n");
  EXPECT_EQ(read("frontier_goals.dat"), "# x y yaw\n");
  const std::string gp = read("map.gp");
  EXPECT_NE(gp.find("set output 'map.png'"), std::string::npos);
  EXPECT_NE(gp.find("set title 'room, s-ave: ORI 0.5'"), std::string::npos);
  for (const char* layer : {"walls", "objects", "path", "object_views", "unreachable", "frontiers"}) {
    EXPECT_NE(gp.find("'map/" + std::string(layer) + ".dat'"), std::string::npos) << layer;
  }
  EXPECT_EQ(gp.find("frontier_goals.dat"), std::string::npos);   // empty: not plotted
  // The frame: walls, objects, poses and frontiers (x 0 to 1, y 0 to 0.5) and 0.5 m round
  // them, not the candidates at x 3.
  EXPECT_NE(gp.find("set xrange [-0.5:1.5]\nset yrange [-0.5:1]"), std::string::npos) << gp;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace save::client
