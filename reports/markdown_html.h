// The subset of Markdown the report's .md files use, as HTML for the report page: headings,
// paragraphs, "- " lists, pipe tables (each in a box that scrolls sideways), **bold** and
// `code`. The .md files stay beside the page as they are; the page shows them as HTML rather
// than as preformatted text that runs off the right edge.
#pragma once

#include <string>

namespace interlock::html {

// `markdown` as HTML; headings shifted down by `heading_shift` levels ("#" -> h(1+shift)).
std::string MarkdownToHtml(const std::string& markdown, int heading_shift = 2);

}  // namespace interlock::html
