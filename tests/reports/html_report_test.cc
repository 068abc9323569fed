// The HTML report: a real study's store (the analytic test through NLopt and HDF5) reported to
// DIR/report/index.html, its plots embedded; opened in headless Chromium (Debian's chromium,
// installed by scripts/setup-deps) the page loads and every image decodes.
#include "reports/html_report.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"

namespace interlock {
namespace {

TEST(HtmlReport, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string RunCommand(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(HtmlReport, PageHoldsThePlotsAndLoadsInHeadlessChromium) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("interlock-html-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  const std::string text = R"({
    "name": "html-check", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "rosenbrock"}},
    "design": {"variables": [{"name": "x0", "lower": -2, "upper": 2, "initial": -1.2},
                             {"name": "x1", "lower": -1, "upper": 3, "initial": 1}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 40,
               "initial_design": {"method": "latin_hypercube", "points": 6}},
    "objective": {"metric": "value"}})";
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(ParseConfigText(text), issues);
  ASSERT_TRUE(issues.empty());
  RunnerOptions o;
  o.out_dir = dir;
  o.quiet = true;
  const StudyOutcome out = RunStudy(spec, text, o);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const ReportFiles files = WriteReportTables(*store, dir + "/report");
  const std::string page = Slurp(dir + "/report/index.html");
  ASSERT_FALSE(page.empty());
  // Two plots for a two-variable optimization: convergence and the design points.
  std::size_t images = 0;
  for (std::size_t at = page.find("data:image/svg+xml;base64,"); at != std::string::npos;
       at = page.find("data:image/svg+xml;base64,", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, 2u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/convergence.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/design_points.svg"));
  EXPECT_NE(page.find("evaluations.csv"), std::string::npos);

  // The browser check: Chromium renders the page and the page's own script counts the images
  // that decoded.
  std::string browser;
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(candidate)) browser = candidate;
  }
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup-deps installs it)";
  const std::string dom = RunCommand(
      browser + " --headless --no-sandbox --disable-gpu --virtual-time-budget=5000 --dump-dom "
                "file://" + dir + "/report/index.html 2>/dev/null");
  const std::regex counts("data-images=\"(\\d+)\" data-images-ok=\"(\\d+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, counts)) << dom.substr(0, 400);
  EXPECT_EQ(m[1].str(), "2");
  EXPECT_EQ(m[2].str(), "2");  // every image decoded
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
