#include "reports/html_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "reports/headline.h"
#include "reports/html_table.h"
#include "reports/markdown_html.h"

namespace interlock {
namespace {

using html::Escape;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What a plot shows, for its caption (the file name says nothing to a reader).
std::string Caption(const std::string& file) {
  static const std::pair<const char*, const char*> kCaptions[] = {
      {"gradation_curves.svg", "Gradation curves: percent passing against sieve size of the best "
                               "design and the references, with the geogrid's aperture and rib "
                               "length."},
      {"rut_vs_cycles.svg", "Rut against load cycles with the geogrid (solid) and without "
                            "(dashed); the band spans the replicates."},
      {"convergence.svg", "The objective of every evaluation in order, and the best so far; "
                          "failed evaluations as crosses and skipped ones as rings along the "
                          "bottom; confirmation runs named."},
      {"design_points.svg", "Every design point, coloured by the objective; grey crosses: skipped "
                            "or failed."},
      {"porosity_profile.svg", "Porosity against height in the best design's layer, before and "
                               "after loading."},
      {"force_extension.svg", "Rib force against extension, against the target stiffness."},
      {"heap_profile.svg", "The heap's surface profile and its fitted slope."},
      {"fidelity_check.svg", "Ruts at the screening fidelity against the confirmation's."},
  };
  const std::string name = std::filesystem::path(file).filename().string();
  for (const auto& [known, caption] : kCaptions) {
    if (name == known) return caption;
  }
  return name;
}

// A render's caption from its name (reports/cyclic_plots.h: evaluation-N-seedS-CASE-VIEW.png).
std::string RenderCaption(const std::string& file) {
  const std::string stem = std::filesystem::path(file).stem().string();
  const bool section = stem.size() > 8 && stem.compare(stem.size() - 8, 8, "-section") == 0;
  const bool stabilized = stem.find("-stabilized") != std::string::npos;
  unsigned evaluation = 0, seed = 0;
  if (std::sscanf(stem.c_str(), "evaluation-%u-seed%u", &evaluation, &seed) != 2) return stem;
  return fmt::format("{}: evaluation {}, seed {}, {} (the last frame it exported)",
                     section ? "Vertical cross-section through the box's centre"
                             : "The geogrid from above, bonds coloured by normal force",
                     evaluation, seed, stabilized ? "with the geogrid" : "without the geogrid");
}

// Plots in the order a reader asks about them: the gradation and the ruts first.
int PlotRank(const std::string& file) {
  static const char* kOrder[] = {"gradation_curves.svg", "rut_vs_cycles.svg", "convergence.svg",
                                 "design_points.svg", "porosity_profile.svg"};
  const std::string name = std::filesystem::path(file).filename().string();
  for (int k = 0; k < 5; ++k) {
    if (name == kOrder[k]) return k;
  }
  return 5;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; margin: 0.3em 0; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.1em; } h4 { font-size: 1em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
.table-wrap { overflow-x: auto; max-width: 100%; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
#headline { background: #f4f8fb; border: 1px solid #c8d8e8; padding: 0.4em 0.8em; }
#headline table { font-size: 0.9em; } .answer { font-size: 1.1em; } .status { margin: 0.3em 0; }
.note { font-size: 0.85em; color: #555; }
figure { margin: 1em 0; } figcaption { font-size: 0.85em; color: #555; }
img { max-width: 100%; border: 1px solid #eee; }
details { margin: 0.5em 0; } summary { cursor: pointer; font-weight: bold; }
.warning { background: #fff3cd; padding: 0.4em; border: 1px solid #e0c060; }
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
  // Where the headline ends on the page [CSS px]: the answer must be on the first screen.
  var headline = document.getElementById('headline');
  if (headline) {
    var box = headline.getBoundingClientRect();
    document.body.setAttribute('data-headline-bottom', String(Math.ceil(box.bottom + window.scrollY)));
  }
  // Tables wider than the page: one that overflows its container and is not inside a box
  // that scrolls sideways within the viewport.
  var tables = document.getElementsByTagName('table'), overflowing = 0;
  for (var t = 0; t < tables.length; ++t) {
    var wrap = tables[t].closest('.table-wrap');
    if (wrap) {
      var style = window.getComputedStyle(wrap).overflowX;
      var scrolls = style === 'auto' || style === 'scroll';
      if (!scrolls || wrap.getBoundingClientRect().right > window.innerWidth) ++overflowing;
    } else if (tables[t].scrollWidth > tables[t].parentElement.clientWidth) {
      ++overflowing;
    }
  }
  document.body.setAttribute('data-tables', String(tables.length));
  document.body.setAttribute('data-tables-overflowing', String(overflowing));
  document.body.setAttribute('data-page-width', String(document.documentElement.scrollWidth));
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

namespace {

void AddFiles(std::string& html, const ResultStore& store, const std::string& directory,
              const std::vector<std::string>& linked) {
  namespace fs = std::filesystem;
  html += "<h2>Files</h2>\n<ul>\n";
  const fs::path store_file = fs::path(store.path());
  std::error_code ec;
  const fs::path relative_store = fs::relative(store_file, fs::path(directory), ec);
  html += fmt::format("<li><a href=\"{0}\">{0}</a> (the HDF5 result store)</li>\n",
                      Escape(ec ? store_file.string() : relative_store.string()));
  for (const std::string& f : linked) {
    const fs::path relative = fs::relative(fs::path(f), fs::path(directory), ec);
    const std::string shown = ec ? f : relative.string();
    const std::string ext = fs::path(f).extension().string();
    html += fmt::format("<li><a href=\"{0}\">{0}</a>{1}</li>\n", Escape(shown),
                        ext == ".xdmf"  ? " (ParaView: <code>paraview FILE</code>)"
                        : ext == ".csv" ? " (full precision, SI units)"
                                        : "");
  }
  html += "</ul>\n";
}

}  // namespace

void WriteHtmlReport(const ResultStore& store, const StudySpec* spec, const std::string& directory,
                     ReportFiles& files) {
  namespace fs = std::filesystem;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>Interlock report: {}</title>\n<style>{}</style>\n<script>{}</script>\n</head>\n<body>\n",
                      Escape(store.study_name()), kStyle, kCheckScript);
  html += fmt::format("<h1>Interlock report: {}</h1>\n", Escape(store.study_name()));
  if (!store.finished()) {
    html += "<p class=\"warning\">The study has not finished (still running, or interrupted): "
            "this report shows what is finished.</p>\n";
  }
  // The answer first (reports/headline.h), then what it rests on.
  html += HeadlineHtml(store, spec);
  if (spec && !spec->description.empty()) {
    html += "<details><summary>The study</summary><p>" + Escape(spec->description) +
            "</p></details>\n";
  }
  std::vector<std::string> svgs, markdown, linked, pngs;
  for (const std::string& f : files.files) {
    const std::string ext = fs::path(f).extension().string();
    if (ext == ".svg") svgs.push_back(f);
    if (ext == ".md") markdown.push_back(f);
    if (ext == ".csv" || ext == ".xdmf" || ext == ".md") linked.push_back(f);
    if (ext == ".png") pngs.push_back(f);
  }
  std::stable_sort(svgs.begin(), svgs.end(),
                   [](const std::string& a, const std::string& b) { return PlotRank(a) < PlotRank(b); });
  // Images embedded as data: URIs, so that the page needs nothing beside it.
  auto figures = [&](const char* heading, const std::vector<std::string>& images, const char* mime) {
    if (images.empty()) return;
    html += fmt::format("<h2>{}</h2>\n", heading);
    for (const std::string& f : images) {
      const std::string caption = mime == std::string("image/png") ? RenderCaption(f) : Caption(f);
      html += fmt::format("<figure data-file=\"{3}\"><img alt=\"{0}\" src=\"data:{1};base64,{2}\">"
                          "<figcaption>{0}</figcaption></figure>\n",
                          Escape(caption), mime, Base64(ReadFile(f)),
                          Escape(fs::path(f).filename().string()));
    }
  };
  figures("Plots", svgs, "image/svg+xml");
  figures("Specimen renders", pngs, "image/png");
  // Sections of other reports (a surrogate model's) go here, between the plots and the tables.
  // The Markdown reports, most specific first, as HTML (their .md files stay beside the page).
  html += "<h2>Tables</h2>\n";
  bool first = true;
  for (const char* preferred : {"optimization.md", "surrogate.md", "cyclic.md", "summary.md",
                                "evaluations.md"}) {
    for (const std::string& f : markdown) {
      if (fs::path(f).filename() != preferred) continue;
      html += fmt::format("<details{}><summary>{}</summary>\n{}</details>\n", first ? " open" : "",
                          preferred, html::MarkdownToHtml(ReadFile(f)));
      first = false;
    }
  }
  for (const std::string& f : linked) {
    if (fs::path(f).filename() != "evaluations.csv") continue;
    html += "<details><summary>evaluations.csv (rounded to 4 significant digits)</summary>\n" +
            html::CsvTable(ReadFile(f), 200) + "</details>\n";
  }
  AddFiles(html, store, directory, linked);
  html += "</body>\n</html>\n";
  const std::string path = directory + "/index.html";
  std::ofstream out(path);
  out << html;
  if (!out) throw StoreError("cannot write " + path);
  files.files.push_back(path);
}

}  // namespace interlock
