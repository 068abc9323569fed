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
#include "tests/reports/cyclic_optimize_store.h"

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

// The page as headless Chromium renders it in a 1280 x 900 window, after its load script ran;
// "" when Chromium is not installed.
std::string DumpDom(const std::string& page) {
  std::string browser;
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(candidate)) browser = candidate;
  }
  if (browser.empty()) return "";
  return RunCommand(browser + " --headless --no-sandbox --disable-gpu --window-size=1280,900 "
                              "--virtual-time-budget=5000 --dump-dom file://" + page +
                    " 2>/dev/null");
}

// The value of <body name="...">, "" when missing.
std::string Attribute(const std::string& dom, const std::string& name) {
  const std::regex value(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, value) ? m[1].str() : "";
}

// The headline ends within the first screen (900 px) and no table runs past the 1280 px page.
void ExpectFirstScreenAndNoWideTable(const std::string& dom) {
  const std::string bottom = Attribute(dom, "data-headline-bottom");
  ASSERT_FALSE(bottom.empty()) << dom.substr(0, 600);
  EXPECT_LE(std::stoi(bottom), 900) << "the headline ends " << bottom << " px down";
  EXPECT_NE(Attribute(dom, "data-tables"), "0");
  EXPECT_EQ(Attribute(dom, "data-tables-overflowing"), "0");
  ASSERT_FALSE(Attribute(dom, "data-page-width").empty());
  EXPECT_LE(std::stoi(Attribute(dom, "data-page-width")), 1280);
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

  EXPECT_EQ(page.find("<pre>"), std::string::npos);  // the Markdown reports are HTML now

  // The browser check: Chromium renders the page at 1280 x 900 and the page's own script counts
  // the images that decoded, measures the headline and the tables.
  const std::string dom = DumpDom(dir + "/report/index.html");
  if (dom.empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup-deps installs it)";
  EXPECT_EQ(Attribute(dom, "data-images"), "2") << dom.substr(0, 400);
  EXPECT_EQ(Attribute(dom, "data-images-ok"), "2");  // every image decoded
  ExpectFirstScreenAndNoWideTable(dom);
  std::filesystem::remove_all(dir);
}

// A cyclic optimization's page: the answer (best gradation, ruts, BM70, Giroud & Han) inside the
// first 900 px, as HTML tables that stay within the page, with every plot decoded.
TEST(HtmlReport, CyclicOptimizationAnswersOnTheFirstScreen) {
  const std::string dir = CyclicOptimizeStore();
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string path = dir + "/report/index.html";
  const std::string page = Slurp(path);
  EXPECT_LT(page.find("id=\"headline\""), page.find("<h2>Plots</h2>"));
  EXPECT_EQ(page.find("<pre>"), std::string::npos);
  EXPECT_NE(page.find("<summary>optimization.md</summary>"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/optimization.md"));  // still written beside
  const std::string dom = DumpDom(path);
  if (dom.empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup-deps installs it)";
  EXPECT_NE(Attribute(dom, "data-images"), "0");
  EXPECT_EQ(Attribute(dom, "data-images"), Attribute(dom, "data-images-ok"));
  ExpectFirstScreenAndNoWideTable(dom);
  // The headline's figures are in what Chromium rendered.
  const std::size_t headline = dom.find("id=\"headline\"");
  ASSERT_NE(headline, std::string::npos);
  const std::string section = dom.substr(headline, dom.find("</section>", headline) - headline);
  for (const char* figure : {"Dmax 48 mm, Dmin 19.2 mm, fines 30 %", "BM70", "11.0 ± 1.0",
                             "Giroud &amp; Han", "finished"}) {
    EXPECT_NE(section.find(figure), std::string::npos) << figure;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
