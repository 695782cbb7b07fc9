// The benchmark matrix as data: its episodes in order, the grid, the checks of the
// pass-through flags, the sweep file's round trip and its tamper check, the episode
// arguments and the two job files.
#include "client/sweep.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace save::client {
namespace {

MatrixSettings TwoWorldsAGridAndTwoRepeats() {
  MatrixSettings s;
  s.worlds = {"a", "b"};
  s.strategies = {"s-ave"};
  s.repeats = 2;
  s.grid = {{"camera-width", {"320", "640"}}};
  s.common = {{"max-steps", "200"}};
  return s;
}

TEST(SweepTest, TheMatrixRunsWorldMajorThenStrategyGridPointAndRepeat) {
  Matrix m;
  std::string error;
  ASSERT_TRUE(BuildMatrix(TwoWorldsAGridAndTwoRepeats(), &m, &error)) << error;
  // 2 worlds x 1 strategy x 2 grid points x 2 repeats.
  ASSERT_EQ(m.episodes.size(), 8u);
  EXPECT_EQ(m.series, (std::vector<std::string>{"s-ave@camera-width=320", "s-ave@camera-width=640"}));
  const Episode& e = m.episodes[5];   // b (4..7), 320 (4, 5), repeat 2
  EXPECT_EQ(e.index, 5);
  EXPECT_EQ(e.world, "b");
  EXPECT_EQ(e.params, "camera-width=320");
  EXPECT_EQ(e.repeat, 2);
  EXPECT_EQ(e.RelativeDir(), "runs/b/s-ave@camera-width=320/r2");
  EXPECT_EQ(m.episodes[2].params, "camera-width=640");
  EXPECT_EQ(m.episodes[2].repeat, 1);

  // Two axes: the first one slowest.
  MatrixSettings s = TwoWorldsAGridAndTwoRepeats();
  s.worlds = {"a"};
  s.repeats = 1;
  ASSERT_TRUE(ParseGrid("camera-width=320,640;views-per-object=1,2,3", &s.grid, &error)) << error;
  ASSERT_TRUE(BuildMatrix(s, &m, &error)) << error;
  ASSERT_EQ(m.episodes.size(), 6u);
  EXPECT_EQ(m.episodes[0].params, "camera-width=320,views-per-object=1");
  EXPECT_EQ(m.episodes[3].params, "camera-width=640,views-per-object=1");
  EXPECT_EQ(m.episodes[5].Series(), "s-ave@camera-width=640,views-per-object=3");

  // Without a grid a series is the strategy and the directory has no parameters.
  s.grid.clear();
  ASSERT_TRUE(BuildMatrix(s, &m, &error)) << error;
  ASSERT_EQ(m.episodes.size(), 1u);
  EXPECT_EQ(m.episodes[0].RelativeDir(), "runs/a/s-ave/r1");
}

TEST(SweepTest, BadGridsAndMatricesAreRefusedNamingWhat) {
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;
  std::string error;
  EXPECT_FALSE(ParseGrid("gain=1,2", &grid, &error));
  EXPECT_NE(error.find("'gain' is not a flag an episode takes"), std::string::npos) << error;
  EXPECT_FALSE(ParseGrid("camera-width=63", &grid, &error));
  EXPECT_NE(error.find("--camera-width must be an integer in [64, 1920], got '63'"), std::string::npos) << error;
  EXPECT_TRUE(ParseGrid("camera-width=64,1920", &grid, &error)) << error;   // the bounds themselves
  EXPECT_FALSE(ParseGrid("views-per-object=1.5", &grid, &error));
  // Integers as the episode's own parser reads them: no exponents, no hex.
  EXPECT_FALSE(ParseGrid("views-per-object=1e1", &grid, &error));
  EXPECT_FALSE(ParseGrid("camera-width=0x100", &grid, &error));
  EXPECT_FALSE(ParseGrid("camera-width=320.0", &grid, &error));
  EXPECT_FALSE(ParseGrid("depth-noise-m=0.6", &grid, &error));
  EXPECT_TRUE(ParseGrid("depth-noise-m=0.005,0.5", &grid, &error)) << error;
  EXPECT_FALSE(ParseGrid("max-steps=1,1", &grid, &error));
  EXPECT_NE(error.find("lists 1 twice"), std::string::npos) << error;
  EXPECT_FALSE(ParseGrid("max-steps=1;max-steps=2", &grid, &error));
  EXPECT_FALSE(ParseGrid("max-steps=", &grid, &error));
  EXPECT_FALSE(ParseGrid("=3", &grid, &error));
  EXPECT_TRUE(ParseGrid("", &grid, &error));
  EXPECT_TRUE(grid.empty());

  Matrix m;
  MatrixSettings s = TwoWorldsAGridAndTwoRepeats();
  s.common.emplace_back("camera-width", "640");
  EXPECT_FALSE(BuildMatrix(s, &m, &error));
  EXPECT_NE(error.find("--camera-width is given both as a flag and in --grid"), std::string::npos) << error;
  s = TwoWorldsAGridAndTwoRepeats();
  s.worlds = {"a", "a"};
  EXPECT_FALSE(BuildMatrix(s, &m, &error));
  EXPECT_NE(error.find("--worlds names 'a' twice"), std::string::npos) << error;
  s.worlds.clear();
  EXPECT_FALSE(BuildMatrix(s, &m, &error));
}

TEST(SweepTest, NumbersReachTheEpisodeAsTheUserWroteThem) {
  EXPECT_EQ(FlagText(0.005), "0.005");
  EXPECT_EQ(FlagText(0.6), "0.6");
  EXPECT_EQ(FlagText(300), "300");
  EXPECT_EQ(FlagText(1e7), "1e+07");
  std::string error;
  EXPECT_TRUE(CheckEpisodeFlag("depth-noise-m", FlagText(0.5), &error)) << error;
  EXPECT_TRUE(CheckEpisodeFlag("budget-sim-s", FlagText(1e7), &error)) << error;
}

TEST(SweepTest, EpisodeArgsAreTheExploreCommandOfTheEpisode) {
  Matrix m;
  std::string error;
  MatrixSettings s = TwoWorldsAGridAndTwoRepeats();
  s.worlds_dir = "/w";
  ASSERT_TRUE(BuildMatrix(s, &m, &error)) << error;
  EXPECT_EQ(EpisodeArgs(m, m.episodes[5], "/sweep", 1),
            (std::vector<std::string>{"explore", "--world", "b", "--strategy", "s-ave", "--out",
                                      "/sweep/runs/b/s-ave@camera-width=320/r2", "--seed", "2", "--oracle-cache",
                                      "/sweep/oracle", "--worlds", "/w", "--max-steps", "200", "--camera-width", "320",
                                      "--compute-threads", "1"}));
  m.settings.oracle_cache = "/home/me/.cache/save/oracle";   // a local run's: absolute, kept
  EXPECT_EQ(EpisodeArgs(m, m.episodes[0], "/x", 2)[10], "/home/me/.cache/save/oracle");
}

class SweepFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) / ("sweep_file_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path() const { return (dir_ / "sweep.tsv").string(); }
  std::string Read() const {
    std::ifstream in(Path());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void Write(const std::string& text) const { std::ofstream(Path(), std::ios::trunc) << text; }
  std::filesystem::path dir_;
};

TEST_F(SweepFileTest, RoundTripsAndRefusesAnEditedOrTruncatedFile) {
  Matrix m, back;
  std::string error;
  MatrixSettings s = TwoWorldsAGridAndTwoRepeats();
  s.worlds_dir = "/w";
  ASSERT_TRUE(BuildMatrix(s, &m, &error)) << error;
  ASSERT_TRUE(WriteSweepFile(m, Path(), &error)) << error;
  EXPECT_FALSE(std::filesystem::exists(Path() + ".tmp"));
  const std::string text = Read();
  EXPECT_NE(text.find("\nepisode\t5\tb\ts-ave\tcamera-width=320\t2\truns/b/s-ave@camera-width=320/r2\n"), std::string::npos)
      << text;
  ASSERT_TRUE(ReadSweepFile(Path(), &back, &error)) << error;
  ASSERT_EQ(back.episodes.size(), 8u);
  EXPECT_EQ(back.settings.worlds_dir, "/w");
  EXPECT_EQ(back.settings.oracle_cache, "oracle");
  EXPECT_EQ(back.series, m.series);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(EpisodeArgs(back, back.episodes[i], "/d", 1), EpisodeArgs(m, m.episodes[i], "/d", 1)) << i;
  }

  // An episode line changed: the line is named.
  std::string edited = text;
  edited.replace(edited.find("\tb\ts-ave\tcamera-width=320\t2\t"), 5, "\ta\ts-");
  Write(edited);
  EXPECT_FALSE(ReadSweepFile(Path(), &back, &error));
  EXPECT_NE(error.find("does not match the settings"), std::string::npos) << error;
  EXPECT_NE(error.find("sweep.tsv:"), std::string::npos) << error;
  // The last episode cut off.
  Write(text.substr(0, text.rfind("episode\t")));
  EXPECT_FALSE(ReadSweepFile(Path(), &back, &error));
  EXPECT_NE(error.find("lists 7 episodes, its settings span 8"), std::string::npos) << error;
  // Not a sweep file at all, and a bad value in one.
  Write("hello\n");
  EXPECT_FALSE(ReadSweepFile(Path(), &back, &error));
  EXPECT_NE(error.find(":1: unknown line 'hello'"), std::string::npos) << error;
  std::string bad = text;
  bad.replace(bad.find("grid\tcamera-width\t320"), 21, "grid\tcamera-width\t32");
  Write(bad);
  EXPECT_FALSE(ReadSweepFile(Path(), &back, &error));
  EXPECT_NE(error.find("--camera-width must be"), std::string::npos) << error;
  EXPECT_FALSE(ReadSweepFile((dir_ / "none.tsv").string(), &back, &error));
  EXPECT_NE(error.find("cannot read"), std::string::npos) << error;
}

TEST(SweepTest, TheJobFilesRunOneEpisodePerTask) {
  Matrix m;
  std::string error;
  ASSERT_TRUE(BuildMatrix(TwoWorldsAGridAndTwoRepeats(), &m, &error)) << error;
  SlurmOptions slurm;
  slurm.save_binary = "/opt/it's/save";
  slurm.base_dir = "/shared/sweep";
  slurm.cpus_per_task = 2;
  slurm.max_parallel = 3;
  slurm.mem_mib = 900;
  const std::string script = SlurmArrayScript(m, slurm);
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("\n#SBATCH --array=0-7%3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("\n#SBATCH --cpus-per-task=2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("\n#SBATCH --mem=900M\n"), std::string::npos) << script;
  EXPECT_EQ(script.find("--partition"), std::string::npos) << script;   // not given: the cluster's default
  EXPECT_NE(script.find("\n#SBATCH --output=/shared/sweep/logs/task-%a.out\n"), std::string::npos) << script;
  // The binary's quote survives the shell.
  EXPECT_NE(script.find("\nexec '/opt/it'\\''s/save' benchmark --task '/shared/sweep'\n"), std::string::npos) << script;
  EXPECT_TRUE(CheckSlurmOptions(slurm, 8, &error)) << error;
  // What an #SBATCH line cannot carry is refused, naming it.
  for (const char* dir : {"/shared/it's here", "/shared/a b", "/shared/100%", "/shared/#1"}) {
    SlurmOptions bad = slurm;
    bad.base_dir = dir;
    EXPECT_FALSE(CheckSlurmOptions(bad, 8, &error)) << dir;
    EXPECT_NE(error.find("choose another --out"), std::string::npos) << error;
  }
  SlurmOptions bad = slurm;
  bad.time_limit = "1:00 --wrap=x";
  EXPECT_FALSE(CheckSlurmOptions(bad, 8, &error));
  EXPECT_NE(error.find("--time-limit"), std::string::npos) << error;
  EXPECT_TRUE(CheckSlurmOptions(slurm, 1001, &error));
  EXPECT_FALSE(CheckSlurmOptions(slurm, 1002, &error));
  EXPECT_NE(error.find("MaxArraySize"), std::string::npos) << error;

  KubernetesOptions k8s;
  k8s.parallelism = 4;
  const std::string job = KubernetesIndexedJob(m, k8s);
  for (const char* want : {"\n  completionMode: Indexed\n", "\n  completions: 8\n", "\n  parallelism: 4\n",
                           "\n  maxFailedIndexes: 8\n", "\n      restartPolicy: Never\n", "memory: 512Mi",
                           "mountPath: \"/sweep\""}) {
    EXPECT_NE(job.find(want), std::string::npos) << want << "\n" << job;
  }
}

}  // namespace
}  // namespace save::client
