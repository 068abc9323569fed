// The limits a config's text is held to before it is parsed (study/config/json_limits.h), and
// the cutting of user values in messages (json_text.h, config_error.h).
#include <gtest/gtest.h>

#include "study/config/config_error.h"
#include "study/config/config_file.h"
#include "study/config/json_limits.h"
#include "study/text/json_text.h"

namespace interlock {
namespace {

TEST(JsonLimits, AnOrdinaryConfigPasses) {
  EXPECT_TRUE(ScanJsonLimits(R"({"a": [1, 2.5e3, -0.1, {"b": "[[[[ not nesting"}], "c": 1e-400})")
                  .empty());
}

TEST(JsonLimits, NestingIsCountedOutsideStringsOnly) {
  JsonLimits limits;
  limits.max_depth = 3;
  EXPECT_TRUE(ScanJsonLimits(R"([[["[[[[[[\"[[["]]])", limits).empty());
  const std::vector<ConfigIssue> deep = ScanJsonLimits("[\n [[[1]]]]", limits);
  ASSERT_EQ(deep.size(), 1u);
  EXPECT_NE(deep[0].rule.find("line 2, column 4"), std::string::npos) << deep[0].rule;
}

TEST(JsonLimits, NumbersBeyondDoubleRangeAreLocated) {
  const std::vector<ConfigIssue> issues = ScanJsonLimits("{\"x\": [1,\n  -2e308, 1e308]}");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].value, "-2e308");
  EXPECT_NE(issues[0].rule.find("line 2, column 3"), std::string::npos) << issues[0].rule;
}

TEST(JsonLimits, AnOversizedTextIsRefusedWhole) {
  JsonLimits limits;
  limits.max_bytes = 10;
  const std::vector<ConfigIssue> issues = ScanJsonLimits(R"({"name": "eleven"})", limits);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].rule.find("at most 10"), std::string::npos);
}

TEST(JsonLimits, TheParserNeverThrowsALibraryException) {
  for (const std::string& text : std::vector<std::string>{std::string("[1e400]"), std::string(100000, '['),
                                 std::string("{\"a\": 1"), std::string("\"\\ud800\"")}) {
    try {
      ParseConfigText(text, "t.json");
      ADD_FAILURE() << "accepted " << text.substr(0, 20);
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
    }
  }
}

TEST(JsonText, CutTextKeepsWholeCharactersAndMarksTheCut) {
  EXPECT_EQ(CutText("short", 10), "short");
  EXPECT_EQ(CutText("abcdefghijk", 8), "abcde...");
  // "é" is two bytes: a cut that would split it backs up before it.
  EXPECT_EQ(CutText("abcd\xc3\xa9xyz", 8), "abcd...");
}

TEST(ConfigIssue, LongValuesAndPointersAreCut) {
  const ConfigIssue issue{"/" + std::string(1000, 'k'), std::string(5000, 'v'), "rule"};
  const std::string text = issue.ToString();
  EXPECT_LT(text.size(), 300u);
  EXPECT_NE(text.find("...: rule"), std::string::npos) << text;
}

}  // namespace
}  // namespace interlock
