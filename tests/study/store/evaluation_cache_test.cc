// EvaluationCache on real files: an outcome comes back bit for bit, the key is the options'
// content (not their text), and an entry that is truncated, not JSON or another key's is an
// error naming the file, never a hit.
#include "study/store/evaluation_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "study/store/sha256.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

class EvaluationCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("interlock-evaluation-cache-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

EvaluationKey Key(std::uint64_t seed = 7) {
  return {"analytic", R"({"function":"sphere","x":[0.1,0.2]})", seed, 1};
}

CachedOutcome Outcome() {
  CachedOutcome o;
  o.metrics = {{"value", 0.1 + 0.2}, {"tiny", 4.9406564584124654e-324}, {"big", 1.7976931348623157e308}};
  o.series.push_back({"rut_vs_cycle", "cycle", "rut [m]", {1, 2, 3}, {1.0 / 3.0, 2e-17, -0.0}});
  o.message = "a note";
  o.wall_seconds = 1.25;
  return o;
}

TEST_F(EvaluationCacheTest, AnOutcomeComesBackBitForBit) {
  const EvaluationCache cache(dir_.string());
  const std::string key = CanonicalKeyText(Key());
  EXPECT_FALSE(cache.Find(key).has_value());
  cache.Store(key, Outcome());
  EXPECT_EQ(cache.EntryPath(key), (dir_ / (Sha256Hex(key) + ".json")).string());
  const std::optional<CachedOutcome> hit = cache.Find(key);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->metrics, Outcome().metrics);
  ASSERT_EQ(hit->series.size(), 1u);
  EXPECT_EQ(hit->series[0].y, Outcome().series[0].y);
  EXPECT_TRUE(std::signbit(hit->series[0].y[2]));
  EXPECT_EQ(hit->message, "a note");
  EXPECT_EQ(hit->wall_seconds, 1.25);
  EXPECT_FALSE(cache.Find(CanonicalKeyText(Key(8))).has_value());
  // No temp file left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(EvaluationCacheTest, TheKeyIsTheOptionsContentNotTheirText) {
  EvaluationKey spaced = Key();
  spaced.resolved_options = R"({ "x": [0.10, 2e-1], "function": "sphere" })";
  EXPECT_EQ(CanonicalKeyText(spaced), CanonicalKeyText(Key()));
  EvaluationKey threads = Key();
  threads.threads = 2;
  EXPECT_NE(CanonicalKeyText(threads), CanonicalKeyText(Key()));
  EXPECT_NE(CanonicalKeyText(Key(8)), CanonicalKeyText(Key()));
  EXPECT_NE(CanonicalKeyText(Key()).find("\"results_format\":" + std::to_string(kResultsFormat)),
            std::string::npos);
  EvaluationKey bad = Key();
  bad.resolved_options = "{not json";
  EXPECT_THROW(CanonicalKeyText(bad), EvaluationCacheError);
}

TEST_F(EvaluationCacheTest, ADamagedOrForeignEntryIsAnErrorNamingTheFile) {
  const EvaluationCache cache(dir_.string());
  const std::string key = CanonicalKeyText(Key());
  cache.Store(key, Outcome());
  const std::string path = cache.EntryPath(key);
  const auto expect_error = [&](const std::string& what) {
    try {
      cache.Find(key);
      ADD_FAILURE() << "no error for " << what;
    } catch (const EvaluationCacheError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("--no-cache"), std::string::npos) << e.what();
    }
  };
  fs::resize_file(path, fs::file_size(path) / 2);
  expect_error("a truncated entry");
  std::ofstream(path, std::ios::trunc) << "";
  expect_error("an empty entry");
  // Another key's well-formed entry under this key's name.
  const std::string other = CanonicalKeyText(Key(8));
  cache.Store(other, Outcome());
  fs::copy_file(cache.EntryPath(other), path, fs::copy_options::overwrite_existing);
  expect_error("a foreign entry");
  std::ofstream(path, std::ios::trunc) << "[1, 2]";
  expect_error("JSON that is not an entry");
}

}  // namespace
}  // namespace interlock
