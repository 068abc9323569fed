#include "reports/markdown_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "reports/html_table.h"

namespace interlock::html {
namespace {

// Escapes the text and turns **bold** and `code` spans into tags.
std::string Inline(const std::string& text) {
  const std::string escaped = Escape(text);
  std::string out;
  bool bold = false, code = false;
  for (std::size_t k = 0; k < escaped.size(); ++k) {
    if (!code && escaped.compare(k, 2, "**") == 0) {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++k;
    } else if (escaped[k] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out.push_back(escaped[k]);
    }
  }
  if (bold) out += "</strong>";
  if (code) out += "</code>";
  return out;
}

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string body = row;
  if (!body.empty() && body.front() == '|') body.erase(0, 1);
  if (!body.empty() && body.back() == '|') body.pop_back();
  std::stringstream in(body);
  for (std::string cell; std::getline(in, cell, '|');) {
    const auto first = cell.find_first_not_of(' ');
    const auto last = cell.find_last_not_of(' ');
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

bool IsRule(const std::string& row) {
  return row.find_first_not_of("|-: ") == std::string::npos && row.find('-') != std::string::npos;
}

}  // namespace

std::string MarkdownToHtml(const std::string& markdown, int heading_shift) {
  std::istringstream in(markdown);
  std::string out, paragraph, line;
  bool in_list = false, in_table = false, header_row = false;
  auto close = [&] {
    if (!paragraph.empty()) out += "<p>" + Inline(paragraph) + "</p>\n";
    paragraph.clear();
    if (in_list) out += "</ul>\n";
    if (in_table) out += "</table></div>\n";
    in_list = in_table = false;
  };
  while (std::getline(in, line)) {
    if (line.empty()) {
      close();
    } else if (line[0] == '#') {
      close();
      const auto level = static_cast<int>(line.find_first_not_of('#'));
      const int h = std::min(6, level + heading_shift);
      out += fmt::format("<h{0}>{1}</h{0}>\n", h, Inline(line.substr(std::min(line.size(), static_cast<std::size_t>(level) + 1))));
    } else if (line[0] == '|') {
      if (!in_table) {
        close();
        out += "<div class=\"table-wrap\"><table>\n";
        in_table = header_row = true;
      }
      if (IsRule(line)) continue;
      const char* cell = header_row ? "th" : "td";
      out += "<tr>";
      for (const std::string& c : Cells(line)) out += fmt::format("<{0}>{1}</{0}>", cell, Inline(c));
      out += "</tr>\n";
      header_row = false;
    } else if (line.rfind("- ", 0) == 0) {
      if (!in_list) {
        close();
        out += "<ul>\n";
        in_list = true;
      }
      out += "<li>" + Inline(line.substr(2)) + "</li>\n";
    } else {
      if (in_list || in_table) close();
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  close();
  return out;
}

}  // namespace interlock::html
