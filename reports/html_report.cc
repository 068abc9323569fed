#include "reports/html_report.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace interlock {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

// One CSV line split on commas, honouring double-quoted fields ("a, b" and "" escapes).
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

// The first max_rows rows and max_columns columns of a CSV file as an HTML table, in a box that
// scrolls sideways rather than widening the page; the CSV keeps every column (a cyclic study's
// evaluations.csv has one per metric, some sixty).
std::string CsvTable(const std::string& csv_text, std::size_t max_rows,
                     std::size_t max_columns = 14) {
  std::istringstream in(csv_text);
  std::string line, html = "<div class=\"table-wrap\"><table>\n";
  std::size_t row = 0, hidden_columns = 0;
  while (std::getline(in, line) && row <= max_rows) {
    const char* cell = row == 0 ? "th" : "td";
    const std::vector<std::string> fields = CsvFields(line);
    html += "<tr>";
    for (std::size_t c = 0; c < fields.size() && c < max_columns; ++c) {
      html += fmt::format("<{0}>{1}</{0}>", cell, Escape(fields[c]));
    }
    if (row == 0 && fields.size() > max_columns) hidden_columns = fields.size() - max_columns;
    html += "</tr>\n";
    ++row;
  }
  if (std::getline(in, line)) html += "<tr><td>… more rows in the CSV file</td></tr>\n";
  html += "</table></div>\n";
  if (hidden_columns > 0) {
    html += fmt::format("<p>{} more columns (every metric, with its unit) in the CSV file.</p>\n",
                        hidden_columns);
  }
  return html;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
table { border-collapse: collapse; font-size: 0.8em; margin: 0.5em 0; }
.table-wrap { overflow-x: auto; max-width: 100%; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }
figure { margin: 1em 0; } figcaption { font-size: 0.85em; color: #555; }
img { max-width: 100%; border: 1px solid #eee; }
.warning { background: #fff3cd; padding: 0.6em; border: 1px solid #e0c060; }
)";

// Counts the decoded images once the page has loaded: the headless-browser check reads it.
constexpr const char* kCheckScript = R"(
window.addEventListener('load', function () {
  var images = document.images, ok = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].complete && images[i].naturalWidth > 0) ++ok;
  }
  document.body.setAttribute('data-images', String(images.length));
  document.body.setAttribute('data-images-ok', String(ok));
});
)";

}  // namespace

std::string Base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) |
                       (static_cast<unsigned char>(bytes[k + 1]) << 8) |
                       static_cast<unsigned char>(bytes[k + 2]);
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], kAlphabet[v & 63]};
  }
  if (k + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[k]) << 16;
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (k + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) |
                       (static_cast<unsigned char>(bytes[k + 1]) << 8);
    out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

void WriteHtmlReport(const ResultStore& store, const StudySpec* spec, const std::string& directory,
                     ReportFiles& files) {
  namespace fs = std::filesystem;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>Interlock report: {}</title>\n<style>{}</style>\n<script>{}</script>\n</head>\n<body>\n",
                      Escape(store.study_name()), kStyle, kCheckScript);
  html += fmt::format("<h1>Interlock report: {}</h1>\n", Escape(store.study_name()));
  if (spec && !spec->description.empty()) html += "<p>" + Escape(spec->description) + "</p>\n";
  if (!store.finished()) {
    html += "<p class=\"warning\">The study has not finished (still running, or interrupted): this "
            "report shows what is finished.</p>\n";
  }
  std::vector<std::string> svgs, markdown, csvs, pngs;
  for (const std::string& f : files.files) {
    const std::string ext = fs::path(f).extension().string();
    if (ext == ".svg") svgs.push_back(f);
    if (ext == ".md") markdown.push_back(f);
    if (ext == ".csv" || ext == ".xdmf") csvs.push_back(f);
    if (ext == ".png") pngs.push_back(f);
  }
  html += "<h2>Files</h2>\n<ul>\n";
  const fs::path store_file = fs::path(store.path());
  std::error_code ec;
  const fs::path relative_store = fs::relative(store_file, fs::path(directory), ec);
  html += fmt::format("<li><a href=\"{0}\">{0}</a> (the HDF5 result store)</li>\n",
                      Escape(ec ? store_file.string() : relative_store.string()));
  for (const std::string& f : csvs) {
    const fs::path relative = fs::relative(fs::path(f), fs::path(directory), ec);
    const std::string shown = ec ? f : relative.string();
    html += fmt::format("<li><a href=\"{0}\">{0}</a>{1}</li>\n", Escape(shown),
                        fs::path(f).extension() == ".xdmf" ? " (ParaView: <code>paraview FILE</code>)" : "");
  }
  html += "</ul>\n";
  // Images embedded as data: URIs, so that the page needs nothing beside it.
  auto figures = [&](const char* heading, const std::vector<std::string>& images, const char* mime) {
    if (images.empty()) return;
    html += fmt::format("<h2>{}</h2>\n", heading);
    for (const std::string& f : images) {
      html += fmt::format("<figure><img alt=\"{0}\" src=\"data:{1};base64,{2}\">"
                          "<figcaption>{0}</figcaption></figure>\n",
                          Escape(fs::path(f).filename().string()), mime, Base64(ReadFile(f)));
    }
  };
  figures("Plots", svgs, "image/svg+xml");
  figures("Specimen renders", pngs, "image/png");
  // The Markdown reports, most specific first, as text (their tables read as-is).
  for (const char* preferred : {"optimization.md", "surrogate.md", "cyclic.md", "summary.md",
                                "evaluations.md"}) {
    for (const std::string& f : markdown) {
      if (fs::path(f).filename() != preferred) continue;
      html += fmt::format("<h2>{}</h2>\n<pre>{}</pre>\n", preferred, Escape(ReadFile(f)));
    }
  }
  for (const std::string& f : csvs) {
    if (fs::path(f).filename() != "evaluations.csv") continue;
    html += "<h2>evaluations.csv</h2>\n" + CsvTable(ReadFile(f), 200);
  }
  html += "</body>\n</html>\n";
  const std::string path = directory + "/index.html";
  std::ofstream out(path);
  out << html;
  if (!out) throw StoreError("cannot write " + path);
  files.files.push_back(path);
}

}  // namespace interlock
