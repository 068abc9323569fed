// The evaluation cache through the real `interlock` executable: a second, different study takes
// a run the first made from the cache and says so, with bit-identical stored numbers; a damaged
// or foreign entry stops the study with exit status 1 and names the file; --no-cache runs
// everything; `interlock cache clear` empties it; another seed or option misses; and without
// --cache or INTERLOCK_CACHE_DIR nothing is cached anywhere.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/cli_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::FreshDir;
using test::ReadText;
using test::RunInterlock;
using test::WriteText;

// Two different studies (other names, kinds of text, replicate counts) whose first two runs are
// the same: the same test options once defaults are filled in (delay_s 0 written out or not,
// other key order) and the same seeds 7 and 8.
constexpr const char* kStudyA = R"({
  "name": "cache-a", "kind": "single",
  "test": {"name": "analytic",
           "parameters": {"function": "sphere", "x0": 0.5, "x1": 1.5, "noise_std": 0.1}},
  "replicates": {"count": 2, "base_seed": 7}
})";
constexpr const char* kStudyB = R"({"kind": "single", "name": "cache-b-other-study",
  "replicates": {"base_seed": 7, "count": 3},
  "test": {"parameters": {"x1": 1.5, "noise_std": 0.1, "delay_s": 0, "x0": 0.5,
                          "function": "sphere"}, "name": "analytic"}})";

std::vector<fs::path> Entries(const fs::path& cache) {
  std::vector<fs::path> out;
  if (!fs::exists(cache)) return out;
  for (const auto& e : fs::directory_iterator(cache)) out.push_back(e.path());
  return out;
}

std::unique_ptr<ResultStore> Open(const fs::path& out) {
  return ResultStore::OpenReadOnly((out / "results.h5").string());
}

std::string RunStudy(const fs::path& config, const fs::path& out, const std::string& flags,
                int expect_status = 0) {
  const CliResult r = RunInterlock("run " + config.string() + " --out " + out.string() + " " +
                                   flags);
  EXPECT_EQ(r.status, expect_status) << r.output;
  return r.output;
}

class CliCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    cache_ = dir_ / "cache";
    a_ = WriteText(dir_ / "a.json", kStudyA);
    b_ = WriteText(dir_ / "b.json", kStudyB);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string CacheFlag() const { return "--cache " + cache_.string(); }

  fs::path dir_, cache_, a_, b_;
};

TEST_F(CliCache, AnotherStudyTakesTheSameRunFromTheCacheBitForBit) {
  const std::string first = RunStudy(a_, dir_ / "a", CacheFlag());
  EXPECT_EQ(first.find("from cache"), std::string::npos) << first;
  EXPECT_EQ(Entries(cache_).size(), 2u);  // one entry per replicate run
  const std::string second = RunStudy(b_, dir_ / "b", CacheFlag());
  EXPECT_NE(second.find("from cache: 2 replicate(s) taken from the evaluation cache " +
                        cache_.string()),
            std::string::npos)
      << second;
  EXPECT_NE(second.find("2 replicate(s) from cache"), std::string::npos) << second;  // progress
  EXPECT_EQ(Entries(cache_).size(), 3u);  // seed 9 ran and was stored

  const auto a = Open(dir_ / "a"), b = Open(dir_ / "b");
  const ReplicateResult& a0 = a->evaluations().at(0).replicates.at(0);
  const std::vector<ReplicateResult>& bs = b->evaluations().at(0).replicates;
  for (std::size_t r = 0; r < 2; ++r) {
    const ReplicateResult& ar = a->evaluations().at(0).replicates.at(r);
    EXPECT_EQ(bs.at(r).metrics, ar.metrics);  // exact: std::map<string, double> ==
    EXPECT_EQ(bs.at(r).value, ar.value);
    EXPECT_EQ(bs.at(r).status, EvaluationStatus::kOk);
    EXPECT_NE(bs.at(r).message.find("from the evaluation cache"), std::string::npos);
  }
  EXPECT_EQ(bs.at(2).message.find("from the evaluation cache"), std::string::npos);
  EXPECT_NE(bs.at(2).value, a0.value);  // another seed: another draw of the noise

  // A warm cache changes no stored number: the same study without the cache.
  RunStudy(b_, dir_ / "b-uncached", "--no-cache");
  EXPECT_EQ(test::StoreEssentials(dir_ / "b"), test::StoreEssentials(dir_ / "b-uncached"));
  const auto u = Open(dir_ / "b-uncached");
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(u->evaluations().at(0).replicates.at(r).metrics, bs.at(r).metrics);
  }
}

TEST_F(CliCache, ATruncatedEntryStopsTheStudyNamingTheFile) {
  RunStudy(a_, dir_ / "a", CacheFlag());
  const std::vector<fs::path> entries = Entries(cache_);
  ASSERT_EQ(entries.size(), 2u);
  for (const fs::path& e : entries) fs::resize_file(e, fs::file_size(e) / 2);
  const std::string output = RunStudy(b_, dir_ / "b", CacheFlag(), 1);
  bool named = false;
  for (const fs::path& e : entries) named = named || output.find(e.string()) != std::string::npos;
  EXPECT_TRUE(named) << output;
  EXPECT_NE(output.find("--no-cache"), std::string::npos) << output;
  EXPECT_NE(output.find("damaged"), std::string::npos) << output;
}

TEST_F(CliCache, AForeignEntryIsRefusedNotUsed) {
  RunStudy(a_, dir_ / "a", CacheFlag());
  std::vector<fs::path> entries = Entries(cache_);
  ASSERT_EQ(entries.size(), 2u);
  // Entry 0 given entry 1's content: well-formed, but another key's text under this name.
  fs::remove(entries[0]);
  fs::copy_file(entries[1], entries[0]);
  const std::string output = RunStudy(b_, dir_ / "b", CacheFlag(), 1);
  EXPECT_NE(output.find(entries[0].string()), std::string::npos) << output;
  EXPECT_NE(output.find("another evaluation"), std::string::npos) << output;
  // --no-cache gets past it, and runs everything.
  const std::string again = RunStudy(b_, dir_ / "b2", "--no-cache");
  EXPECT_EQ(again.find("from cache"), std::string::npos) << again;
}

TEST_F(CliCache, NoCacheRunsAgainAndStoresNothing) {
  RunStudy(a_, dir_ / "a", CacheFlag());
  const std::string entry = ReadText(Entries(cache_).at(0));
  const std::string output = RunStudy(b_, dir_ / "b", "--no-cache");
  EXPECT_EQ(output.find("from cache"), std::string::npos) << output;
  EXPECT_EQ(Entries(cache_).size(), 2u);
  EXPECT_EQ(ReadText(Entries(cache_).at(0)), entry);
  // --cache and --no-cache together are a contradiction: bad input.
  EXPECT_EQ(RunInterlock("run " + b_.string() + " --out " + (dir_ / "c").string() + " " +
                         CacheFlag() + " --no-cache").status,
            2);
}

TEST_F(CliCache, CacheClearEmptiesItAndLeavesOtherFiles) {
  RunStudy(a_, dir_ / "a", CacheFlag());
  WriteText(cache_ / "notes.txt", "mine");
  const CliResult cleared = RunInterlock("cache clear " + CacheFlag());
  EXPECT_EQ(cleared.status, 0) << cleared.output;
  EXPECT_NE(cleared.output.find("removed 2"), std::string::npos) << cleared.output;
  const std::vector<fs::path> left = Entries(cache_);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].filename(), "notes.txt");
  const std::string output = RunStudy(b_, dir_ / "b", CacheFlag());
  EXPECT_EQ(output.find("from cache"), std::string::npos) << output;
  // Without a directory to clear: bad input, said.
  const CliResult none = RunInterlock("cache clear");
  EXPECT_EQ(none.status, 2) << none.output;
  EXPECT_NE(none.output.find("INTERLOCK_CACHE_DIR"), std::string::npos) << none.output;
}

TEST_F(CliCache, AnotherSeedOrOptionMisses) {
  RunStudy(a_, dir_ / "a", CacheFlag());
  std::string other_seed = kStudyA;
  other_seed.replace(other_seed.find("\"base_seed\": 7"), 14, "\"base_seed\": 9");
  const std::string seed_output = RunStudy(WriteText(dir_ / "seed.json", other_seed), dir_ / "s",
                                      CacheFlag());
  EXPECT_EQ(seed_output.find("from cache"), std::string::npos) << seed_output;
  std::string other_option = kStudyA;
  other_option.replace(other_option.find("\"noise_std\": 0.1"), 16, "\"noise_std\": 0.2");
  const std::string option_output = RunStudy(WriteText(dir_ / "option.json", other_option),
                                        dir_ / "o", CacheFlag());
  EXPECT_EQ(option_output.find("from cache"), std::string::npos) << option_output;
  EXPECT_EQ(Entries(cache_).size(), 6u);
}

TEST_F(CliCache, OffUnlessAskedForAndTheEnvironmentTurnsItOn) {
  // No flag, no INTERLOCK_CACHE_DIR: nothing is written under HOME or XDG_CACHE_HOME.
  const fs::path home = dir_ / "home";
  fs::create_directories(home);
  const std::string env = "HOME=" + home.string() + " XDG_CACHE_HOME=" + (home / "xdg").string();
  const std::string plain = "env -u INTERLOCK_CACHE_DIR " + env + " " + INTERLOCK_CLI + " run ";
  ASSERT_EQ(std::system((plain + a_.string() + " --quiet --out " + (dir_ / "a").string()).c_str()),
            0);
  EXPECT_TRUE(fs::is_empty(home));
  // INTERLOCK_CACHE_DIR turns it on; --no-cache off again.
  const std::string with_env = "env INTERLOCK_CACHE_DIR=" + cache_.string() + " " +
                               INTERLOCK_CLI + " run ";
  ASSERT_EQ(std::system((with_env + a_.string() + " --quiet --out " + (dir_ / "e").string())
                            .c_str()),
            0);
  EXPECT_EQ(Entries(cache_).size(), 2u);
  fs::remove_all(cache_);
  ASSERT_EQ(std::system((with_env + a_.string() + " --quiet --no-cache --out " +
                         (dir_ / "n").string()).c_str()),
            0);
  EXPECT_FALSE(fs::exists(cache_));
}

}  // namespace
}  // namespace interlock
