// LoadConfigFile / ParseConfigText: verbatim text, syntax errors by line and column,
// unreadable files and repeated keys as ConfigErrors.
#include "study/config/config_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "study/config/config_error.h"

namespace interlock {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

ConfigError CatchParse(const std::string& text) {
  try {
    ParseConfigText(text, "inline.json");
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError for: " << text;
  return ConfigError("", {});
}

TEST(ConfigFile, KeepsTheVerbatimTextAndParses) {
  const std::string text = "{ \"name\" : \"a\",\n  \"threads\": 2 }\n";
  const LoadedConfig loaded = LoadConfigFile(WriteTemp("verbatim.json", text));
  EXPECT_EQ(loaded.text, text);
  EXPECT_EQ(loaded.document.at("name"), "a");
  EXPECT_EQ(loaded.document.at("threads"), 2);
}

TEST(ConfigFile, MalformedJsonNamesLineAndColumn) {
  const ConfigError error = CatchParse("{\n  \"name\": \"x\",\n  \"kind\": }\n");
  ASSERT_EQ(error.issues().size(), 1u);
  EXPECT_EQ(error.issues()[0].pointer, "");
  EXPECT_EQ(error.issues()[0].value, "");
  EXPECT_EQ(error.issues()[0].rule.rfind("malformed JSON at line 3, column 11: ", 0), 0u)
      << error.issues()[0].rule;
  // nlohmann's own "[json.exception...]" prefix is not repeated.
  EXPECT_EQ(error.issues()[0].rule.find("json.exception"), std::string::npos);
  EXPECT_EQ(error.file(), "inline.json");
}

TEST(ConfigFile, MalformedJsonOnTheFirstLineAndAtTheEnd) {
  EXPECT_EQ(
      CatchParse("[1, 2,, 3]").issues()[0].rule.rfind("malformed JSON at line 1, column 7", 0), 0u);
  // Unterminated document: the position is just past the last byte.
  const std::string rule = CatchParse("{\"a\": [1,\n2").issues()[0].rule;
  EXPECT_EQ(rule.rfind("malformed JSON at line 2, column 2", 0), 0u) << rule;
}

TEST(ConfigFile, MissingFileIsAConfigError) {
  try {
    LoadConfigFile("/nonexistent/dir/study.json");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& error) {
    ASSERT_EQ(error.issues().size(), 1u);
    EXPECT_EQ(error.issues()[0].pointer, "");
    EXPECT_NE(error.issues()[0].rule.find("cannot open"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("/nonexistent/dir/study.json"), std::string::npos);
  }
}

TEST(ConfigFile, DirectoryIsAConfigError) {
  EXPECT_THROW(LoadConfigFile(::testing::TempDir()), ConfigError);
}

TEST(ConfigFile, RepeatedKeysAreErrorsAtTheirPointers) {
  const ConfigError error =
      CatchParse(R"({"a": 1, "b": [{"x": 1}, {"x": 2, "x": 3}], "a": 2, "c/d": {"e": 0, "e": 1}})");
  ASSERT_EQ(error.issues().size(), 3u) << error.what();
  EXPECT_EQ(error.issues()[0].pointer, "/b/1/x");
  EXPECT_EQ(error.issues()[1].pointer, "/a");
  EXPECT_EQ(error.issues()[2].pointer, "/c~1d/e");
  EXPECT_NE(error.issues()[0].rule.find("duplicate key 'x'"), std::string::npos);
}

TEST(ConfigError, WhatListsEveryIssueOnItsOwnLine) {
  const ConfigError error("s.json",
                          {{"/a", "1", "must be >= 2"}, {"/b", "", "required key 'b' is missing"}});
  const std::string what = error.what();
  EXPECT_NE(what.find("s.json"), std::string::npos);
  EXPECT_NE(what.find("\n  /a = 1: must be >= 2"), std::string::npos) << what;
  EXPECT_NE(what.find("\n  /b: required key 'b' is missing"), std::string::npos) << what;
  EXPECT_EQ(ConfigIssue({"", "", "malformed"}).ToString(), "(document): malformed");
}

}  // namespace
}  // namespace interlock
