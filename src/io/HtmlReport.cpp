#include "io/HtmlReport.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace galm::io {

namespace {

std::string number(const nlohmann::json& v, const char* format = "%.4g") {
  if (!v.is_number()) return "-";
  char b[48];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}

std::string percent(const nlohmann::json& v) {
  if (!v.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * v.get<double>());
  return b;
}

// The dihedral histogram (10-degree bins) as bars.
std::string histogramSvg(const nlohmann::json& bins) {
  const int width = 540, height = 200, n = int(bins.size());
  std::ostringstream s;
  s << "<svg class=\"histogram\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height + 30
    << "\">\n<title>dihedral angles, 10-degree bins</title>\n";
  double top = 1;
  for (const auto& b : bins) top = std::max(top, b.get<double>());
  for (int i = 0; i < n; ++i) {
    const double c = bins[size_t(i)].get<double>();
    const double h = c > 0 ? std::max(1.0, height * c / top) : 0;
    const int x = 10 + i * (width - 20) / std::max(1, n);
    s << "<rect class=\"bin\" x=\"" << x << "\" y=\"" << height - h << "\" width=\"" << (width - 20) / std::max(1, n) - 2
      << "\" height=\"" << h << "\" fill=\"" << (i >= 17 ? "#d55e00" : "#0072b2") << "\"><title>" << i * 10 << "-"
      << i * 10 + 10 << " deg: " << std::int64_t(c) << "</title></rect>\n";
    if (i % 3 == 0) s << "<text x=\"" << x << "\" y=\"" << height + 14 << "\" font-size=\"10\">" << i * 10 << "</text>\n";
  }
  s << "<text x=\"10\" y=\"" << height + 28 << "\" font-size=\"10\">dihedral angle (degrees); bar height: tets</text>\n</svg>\n";
  return s.str();
}

}  // namespace

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '"' ? "&quot;" : std::string(1, c);
  return out;
}

std::string htmlReport(const std::string& title, const std::string& reportJson, const std::vector<std::string>& slices) {
  const nlohmann::json j = nlohmann::json::parse(reportJson, nullptr, false);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escapeHtml(title) << "</title>\n"
    << "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}td,th{border:1px solid #bbb;"
       "padding:2px 6px;text-align:right}th{background:#eee}td:first-child{text-align:left}.bad{color:#b00}</style>"
       "</head><body>\n<h1>"
    << escapeHtml(title) << "</h1>\n";
  if (j.is_discarded()) return h.str() + "<p>The quality report could not be read.</p></body></html>\n";
  const auto& counts = j.value("counts", nlohmann::json::object());
  h << "<table class=\"figures\"><tr><th>tets</th><th>prisms</th><th>pyramids</th><th>inverted</th>"
       "<th>largest dihedral</th><th>smallest dihedral</th></tr>\n<tr><td>"
    << number(counts.value("tet", nlohmann::json()), "%.0f") << "</td><td>" << number(counts.value("prism", nlohmann::json()), "%.0f")
    << "</td><td>" << number(counts.value("pyramid", nlohmann::json()), "%.0f") << "</td><td>"
    << number(j.value("inverted", nlohmann::json()), "%.0f") << "</td><td>"
    << number(j.contains("dihedral") ? j["dihedral"].value("max", nlohmann::json()) : nlohmann::json(), "%.2f")
    << "</td><td>" << number(j.contains("dihedral") ? j["dihedral"].value("min", nlohmann::json()) : nlohmann::json(), "%.2f")
    << "</td></tr></table>\n";
  if (j.contains("layers") && j["layers"].contains("faces")) {
    const auto& totals = j["layers"].value("totals", nlohmann::json::object());
    h << "<h2>Boundary layers: requested and achieved</h2>\n<p>coverage " << percent(totals.value("coverage", nlohmann::json()))
      << ", first height within tolerance at " << percent(totals.value("firstHeightShare", nlohmann::json()))
      << " of the wall nodes</p>\n<table class=\"layers\"><tr><th>face</th><th>side</th><th>layers req</th>"
         "<th>layers min / median</th><th>first req</th><th>first median</th><th>total req</th><th>total min / median</th>"
         "<th>coverage</th><th>first within tolerance</th></tr>\n";
    for (const auto& f : j["layers"]["faces"]) {
      const auto& req = f.value("requested", nlohmann::json::object());
      const auto& got = f.value("achieved", nlohmann::json::object());
      auto part = [&](const char* what, const char* which) {
        return got.contains(what) ? got[what].value(which, nlohmann::json()) : nlohmann::json();
      };
      const double coverage = f.value("coverage", 1.0);
      h << "<tr class=\"face-row\"><td>" << escapeHtml(f.value("name", std::string("?"))) << "</td><td>"
        << f.value("side", 0) << "</td><td>" << number(req.value("count", nlohmann::json()), "%.0f") << "</td><td>"
        << number(part("count", "min"), "%.0f") << " / " << number(part("count", "median"), "%.0f") << "</td><td>"
        << number(req.value("first", nlohmann::json())) << "</td><td>" << number(part("first", "median")) << "</td><td>"
        << number(req.value("total", nlohmann::json())) << "</td><td>" << number(part("total", "min")) << " / "
        << number(part("total", "median")) << "</td><td" << (coverage < 0.9 ? " class=\"bad\"" : "") << ">"
        << percent(f.value("coverage", nlohmann::json())) << "</td><td>"
        << percent(f.value("firstHeightShare", nlohmann::json())) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  if (j.contains("dihedral") && j["dihedral"].contains("histogram") && j["dihedral"]["histogram"].is_array())
    h << "<h2>Dihedral angles</h2>\n" << histogramSvg(j["dihedral"]["histogram"]);
  if (!slices.empty()) {
    h << "<h2>Slices through the mesh, coloured by layer</h2>\n";
    for (const std::string& s : slices) h << "<figure>" << s << "</figure>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace galm::io
