#include "common/flags.h"

#include <gtest/gtest.h>

namespace save {
namespace {

struct Fixture {
  std::string listen = "127.0.0.1:1";
  double rate = 1.5;
  int64_t count = 3;
  bool json = false;
  FlagParser parser{"prog", "does things"};
  Fixture() {
    parser.AddString("listen", &listen, "ADDR", "where");
    parser.AddDouble("rate", &rate, "HZ", "how often");
    parser.AddInt("count", &count, "N", "how many");
    parser.AddBool("json", &json, "as json");
  }
  FlagParser::Result Parse(std::vector<const char*> args) {
    args.insert(args.begin(), "prog");
    return parser.Parse(static_cast<int>(args.size()), args.data());
  }
};

TEST(FlagParserTest, AUsageErrorNamesTheProgramPointsAtHelpAndIsExitCodeTwo) {
  FlagParser flags("save demo", "a demo");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(flags.UsageError("--world is required"), 2);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "save demo: --world is required (see save demo --help)\n");
}

TEST(FlagParserTest, DefaultsStayWhenNothingIsGiven) {
  Fixture f;
  EXPECT_EQ(f.Parse({}), FlagParser::Result::kOk);
  EXPECT_EQ(f.listen, "127.0.0.1:1");
  EXPECT_EQ(f.rate, 1.5);
  EXPECT_FALSE(f.parser.WasSet("listen"));
}

TEST(FlagParserTest, AcceptsSpaceAndEqualsForms) {
  Fixture f;
  EXPECT_EQ(f.Parse({"--listen", "0.0.0.0:9", "--rate=2.25", "--count", "-4", "--json"}), FlagParser::Result::kOk);
  EXPECT_EQ(f.listen, "0.0.0.0:9");
  EXPECT_EQ(f.rate, 2.25);
  EXPECT_EQ(f.count, -4);
  EXPECT_TRUE(f.json);
  EXPECT_TRUE(f.parser.WasSet("rate"));
}

TEST(FlagParserTest, RejectsUnknownFlagsMalformedNumbersAndMissingValues) {
  Fixture a;
  EXPECT_EQ(a.Parse({"--nope"}), FlagParser::Result::kError);
  EXPECT_NE(a.parser.error().find("--nope"), std::string::npos);
  Fixture b;
  EXPECT_EQ(b.Parse({"--rate", "fast"}), FlagParser::Result::kError);
  EXPECT_NE(b.parser.error().find("fast"), std::string::npos);
  Fixture c;
  EXPECT_EQ(c.Parse({"--rate", "nan"}), FlagParser::Result::kError);
  Fixture d;
  EXPECT_EQ(d.Parse({"--count", "1.5"}), FlagParser::Result::kError);
  Fixture e;
  EXPECT_EQ(e.Parse({"--listen"}), FlagParser::Result::kError);
  Fixture g;
  EXPECT_EQ(g.Parse({"stray"}), FlagParser::Result::kError);
}

TEST(FlagParserTest, HelpIsRecognisedAndUsageListsEveryFlagWithItsDefault) {
  Fixture f;
  EXPECT_EQ(f.Parse({"--rate", "3", "--help"}), FlagParser::Result::kHelp);
  const std::string usage = f.parser.Usage();
  EXPECT_NE(usage.find("usage: prog"), std::string::npos);
  EXPECT_NE(usage.find("--listen ADDR"), std::string::npos);
  EXPECT_NE(usage.find("(default: 1.5)"), std::string::npos);
  EXPECT_NE(usage.find("--help"), std::string::npos);
}

TEST(FlagParserTest, AHelpTextThatStatesItsDefaultIsNotFollowedByTheRawValue) {
  double budget = 0.0;
  int64_t steps = 200;
  FlagParser parser("prog", "test");
  parser.AddDouble("budget", &budget, "S", "stop after this much time (default: no limit)");
  parser.AddInt("steps", &steps, "N", "decisions at most");
  const std::string usage = parser.Usage();
  EXPECT_NE(usage.find("(default: no limit)\n"), std::string::npos) << usage;
  EXPECT_EQ(usage.find("(default: 0)"), std::string::npos) << usage;
  EXPECT_NE(usage.find("decisions at most (default: 200)"), std::string::npos) << usage;
}

TEST(FlagParserTest, ParseOrExitGivesTheDocumentedCodes) {
  Fixture f;
  const char* bad[] = {"prog", "--bogus"};
  EXPECT_EQ(f.parser.ParseOrExit(2, bad), 2);
  Fixture g;
  const char* ok[] = {"prog", "--count", "7"};
  EXPECT_EQ(g.parser.ParseOrExit(3, ok), -1);
  EXPECT_EQ(g.count, 7);
}

}  // namespace
}  // namespace save
