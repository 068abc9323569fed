// HTML tables for the report page: numbers rounded to what they mean (4 significant digits),
// units in the header, in a box that scrolls sideways rather than widening the page. The CSV and
// HDF5 files keep full precision; these tables are for reading.
#pragma once

#include <string>
#include <vector>

namespace interlock::html {

// `text` with <, >, &, " escaped.
std::string Escape(const std::string& text);

// A number for a person: an integer as an integer (up to 15 digits), anything else to
// `digits` significant digits without trailing zeros ("0.69999999999999996" -> "0.7");
// "—" for NaN.
std::string Significant(double value, int digits = 4);

// How a CSV column is shown: its header text with the unit in brackets and the factor that
// takes its SI values to that unit. Lengths (suffix "_m") in mm, "_m_per_cycle" in mm/cycle,
// "_Pa" in kPa, other suffixes (_N, _s, _kg, _J) as they are; a name without one is shown as is.
struct ColumnUnit {
  std::string header;   // "rut unstabilized [mm]"
  double factor = 1.0;  // shown = factor × CSV value
};
ColumnUnit ColumnUnitOf(const std::string& column);

// One CSV line split on commas, honouring double-quoted fields ("a, b" and "" escapes).
std::vector<std::string> CsvFields(const std::string& line);

// The first max_rows rows and max_columns columns of a CSV text as an HTML table: headers with
// their unit, numeric cells converted and rounded, others escaped; a line under it says how many
// rows and columns more the CSV holds.
std::string CsvTable(const std::string& csv_text, std::size_t max_rows,
                     std::size_t max_columns = 14);

// A table from already formatted cells (escaped here); `header` may be empty.
std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows);

}  // namespace interlock::html
