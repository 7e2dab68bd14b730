// The comparison report as one HTML page (no scripts, no external files
// beyond the PNGs beside it), readable in any browser and printable.
#include <cranio/core/atomic_file.h>
#include <cranio/report.h>
#include <sstream>

namespace cranio {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

void write_html_report(const HtmlReport& r, const std::filesystem::path& path) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(r.title)
    << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse;"
       "margin:1em 0}td,th{border:1px solid #999;padding:0.25em 0.6em;text-align:right}th{background:#eee}"
       "td:first-child,th:first-child{text-align:left}figure{display:inline-block;margin:0.3em}"
       "img{width:15em}figcaption{font-size:small;text-align:center}</style></head><body>\n";
  h << "<h1>" << escape(r.title) << "</h1>\n<table>\n";
  for (const auto& [k, v] : r.facts) h << "<tr><th>" << escape(k) << "</th><td>" << escape(v) << "</td></tr>\n";
  h << "</table>\n";
  for (const HtmlTable& t : r.tables) {
    h << "<table><caption>" << escape(t.caption) << "</caption>\n<tr>";
    for (const auto& c : t.header) h << "<th>" << escape(c) << "</th>";
    h << "</tr>\n";
    for (const auto& row : t.rows) {
      h << "<tr>";
      for (const auto& c : row) h << "<td>" << escape(c) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  for (const HtmlFigureGroup& g : r.figures) {
    h << "<h2>" << escape(g.caption) << "</h2>\n<div>";
    for (const auto& img : g.images)
      h << "<figure><img src=\"" << escape(img) << "\" alt=\"" << escape(img) << "\"><figcaption>" << escape(img)
        << "</figcaption></figure>";
    h << "</div>\n";
  }
  if (!r.note.empty()) h << "<p><em>" << escape(r.note) << "</em></p>\n";
  h << "</body></html>\n";
  write_text_atomically(path, h.str());
}

}  // namespace cranio
