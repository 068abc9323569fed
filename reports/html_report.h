// DIR/report/index.html: the study's report as one self-contained page that opens from disk —
// first the answer (reports/headline.h: the best design, its ruts beside the references', the
// status), then every plot embedded as a data: URI (nothing to fetch) with a caption saying what
// it shows, the Markdown reports as HTML tables (reports/markdown_html.h; the .md files stay
// beside it), evaluations.csv as a rounded HTML table, and links to the CSV files (full
// precision) and the HDF5 store. A script in the page checks it once loaded and writes into
// <body>: data-images / data-images-ok (images that decoded), data-headline-bottom (where the
// headline ends [px]), data-tables / data-tables-overflowing (tables wider than their box and
// not in one that scrolls within the viewport) and data-page-width, so that a headless browser
// can verify the page (tests/reports/html_report_test.cc with Chromium).
#pragma once

#include <string>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

// Writes index.html from the files already in `files` (tables and plots written before it).
void WriteHtmlReport(const ResultStore& store, const StudySpec* spec, const std::string& directory,
                     ReportFiles& files);

// RFC 4648 base64 of `bytes` (for the data: URIs).
std::string Base64(const std::string& bytes);

}  // namespace interlock
