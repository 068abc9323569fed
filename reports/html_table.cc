#include "reports/html_table.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace interlock::html {

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

std::string Significant(double value, int digits) {
  if (!std::isfinite(value)) return std::isnan(value) ? "—" : (value > 0 ? "∞" : "−∞");
  if (value == std::round(value) && std::abs(value) < 1e15) return fmt::format("{:.0f}", value);
  // {:g} drops trailing zeros; a magnitude outside [1e-4, 1e6) goes to exponent form.
  return fmt::format("{:.{}g}", value, digits);
}

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Spaced(std::string name) {
  for (char& c : name) {
    if (c == '_') c = ' ';
  }
  return name;
}

// A whole CSV field read as a number; false for text, empty fields and partial numbers.
bool ParseNumber(const std::string& field, double& value) {
  if (field.empty()) return false;
  char* end = nullptr;
  value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size();
}

}  // namespace

ColumnUnit ColumnUnitOf(const std::string& column) {
  // Longest suffix first: "_m_per_cycle" before "_m".
  struct Suffix {
    const char* suffix;
    const char* unit;
    double factor;
  };
  static constexpr Suffix kSuffixes[] = {
      {"_m_per_cycle", "mm/cycle", 1e3}, {"_m", "mm", 1e3}, {"_Pa", "kPa", 1e-3},
      {"_N", "N", 1.0},  {"_s", "s", 1.0},   {"_kg", "kg", 1.0}, {"_J", "J", 1.0},
  };
  for (const Suffix& s : kSuffixes) {
    if (EndsWith(column, s.suffix)) {
      const std::string base = column.substr(0, column.size() - std::string(s.suffix).size());
      return {fmt::format("{} [{}]", Spaced(base), s.unit), s.factor};
    }
  }
  return {Spaced(column), 1.0};
}

std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        fields.back().push_back('"');
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back().push_back(c);
    }
  }
  return fields;
}

std::string CsvTable(const std::string& csv_text, std::size_t max_rows, std::size_t max_columns) {
  std::istringstream in(csv_text);
  std::string line, html = "<div class=\"table-wrap\"><table>\n";
  std::vector<ColumnUnit> units;
  std::size_t row = 0, hidden_columns = 0, hidden_rows = 0;
  while (std::getline(in, line)) {
    if (row > max_rows) {
      ++hidden_rows;
      continue;
    }
    const std::vector<std::string> fields = CsvFields(line);
    html += "<tr>";
    for (std::size_t c = 0; c < fields.size() && c < max_columns; ++c) {
      if (row == 0) {
        units.push_back(ColumnUnitOf(fields[c]));
        html += "<th>" + Escape(units.back().header) + "</th>";
        continue;
      }
      double value = 0.0;
      if (ParseNumber(fields[c], value)) {
        const double factor = c < units.size() ? units[c].factor : 1.0;
        html += "<td class=\"num\">" + Significant(factor * value) + "</td>";
      } else {
        html += "<td>" + Escape(fields[c]) + "</td>";
      }
    }
    if (row == 0 && fields.size() > max_columns) hidden_columns = fields.size() - max_columns;
    html += "</tr>\n";
    ++row;
  }
  html += "</table></div>\n";
  if (hidden_rows > 0 || hidden_columns > 0) {
    html += fmt::format("<p class=\"note\">{}{}{} in the CSV file (full precision, SI units).</p>\n",
                        hidden_rows > 0 ? fmt::format("{} more rows", hidden_rows) : "",
                        hidden_rows > 0 && hidden_columns > 0 ? " and " : "",
                        hidden_columns > 0 ? fmt::format("{} more columns", hidden_columns) : "");
  }
  return html;
}

std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) {
  std::string html = "<div class=\"table-wrap\"><table>\n";
  if (!header.empty()) {
    html += "<tr>";
    for (const std::string& h : header) html += "<th>" + Escape(h) + "</th>";
    html += "</tr>\n";
  }
  for (const auto& row : rows) {
    html += "<tr>";
    for (const std::string& cell : row) html += "<td>" + Escape(cell) + "</td>";
    html += "</tr>\n";
  }
  return html + "</table></div>\n";
}

}  // namespace interlock::html
