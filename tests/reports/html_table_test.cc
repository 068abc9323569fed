// The report page's tables (reports/html_table.h, reports/markdown_html.h): numbers rounded to
// 4 significant digits with units in the header, lengths in mm; Markdown tables as <table>.
#include "reports/html_table.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reports/markdown_html.h"

namespace interlock::html {
namespace {

TEST(HtmlTable, NumbersRoundedToFourSignificantDigits) {
  EXPECT_EQ(Significant(0.69999999999999996), "0.7");
  EXPECT_EQ(Significant(12.345678), "12.35");
  EXPECT_EQ(Significant(1234567.0), "1234567");  // an integer (a seed, a count) stays whole
  EXPECT_EQ(Significant(1.5e-6), "1.5e-06");
  EXPECT_EQ(Significant(std::nan("")), "—");
}

TEST(HtmlTable, ColumnUnitsFromTheCsvSuffix) {
  EXPECT_EQ(ColumnUnitOf("rut_m").header, "rut [mm]");
  EXPECT_DOUBLE_EQ(ColumnUnitOf("rut_m").factor, 1e3);
  EXPECT_EQ(ColumnUnitOf("rut_slope_late_m_per_cycle").header, "rut slope late [mm/cycle]");
  EXPECT_EQ(ColumnUnitOf("plate_pressure_Pa").header, "plate pressure [kPa]");
  EXPECT_EQ(ColumnUnitOf("fines_mass_fraction").header, "fines mass fraction");
  EXPECT_DOUBLE_EQ(ColumnUnitOf("fines_mass_fraction").factor, 1.0);
}

TEST(HtmlTable, CsvTableShowsRoundedValuesInTheHeadersUnit) {
  const std::string html =
      CsvTable("index,status,fines_mass_fraction,rut_m\n3,ok,0.69999999999999996,0.012345678\n"
               "4,\"failed: a, b\",0.4,\n",
               10);
  EXPECT_NE(html.find("<th>fines mass fraction</th><th>rut [mm]</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"num\">0.7</td><td class=\"num\">12.35</td>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<td>failed: a, b</td>"), std::string::npos);
  EXPECT_EQ(html.find("0.69999"), std::string::npos);
  EXPECT_NE(html.find("class=\"table-wrap\""), std::string::npos);
}

TEST(HtmlTable, CsvTableSaysWhatItLeftOut) {
  const std::string html = CsvTable("a,b,c\n1,2,3\n4,5,6\n7,8,9\n", 1, 2);
  EXPECT_NE(html.find("2 more rows and 1 more columns in the CSV file"), std::string::npos) << html;
  EXPECT_EQ(html.find("<td class=\"num\">4</td>"), std::string::npos);
}

TEST(MarkdownHtml, TablesListsAndHeadingsBecomeHtmlNotPreformattedText) {
  const std::string html = MarkdownToHtml(
      "# Optimization: x\n\nObjective: **rut** in `m`.\n\n| a | b |\n|---|---|\n| 1 | 2 < 3 |\n\n"
      "- one\n- two\n");
  EXPECT_NE(html.find("<h3>Optimization: x</h3>"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>Objective: <strong>rut</strong> in <code>m</code>.</p>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("<tr><th>a</th><th>b</th></tr>\n<tr><td>1</td><td>2 &lt; 3</td></tr>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("<ul>\n<li>one</li>\n<li>two</li>\n</ul>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<pre>"), std::string::npos);
  EXPECT_EQ(html.find("|---|"), std::string::npos);
}

}  // namespace
}  // namespace interlock::html
