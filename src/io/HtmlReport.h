#pragma once
/// \file HtmlReport.h
/// A run's report as one self-contained HTML page (no server, no script): the figures of
/// the quality report, the per-face table of requested against achieved layers, the
/// dihedral-angle histogram and slices through the mesh (MeshSlice.h), all drawn as SVG by
/// galm itself. `galm mesh --report-html FILE` writes it; `galm batch` writes one per job.

#include <string>
#include <vector>

namespace galm::io {

/// The page of one run: `reportJson` is its quality report (with the layers section when
/// there are layers), `slices` are <svg> elements to show.
std::string htmlReport(const std::string& title, const std::string& reportJson, const std::vector<std::string>& slices);

/// `text` with &, <, > and " escaped for HTML.
std::string escapeHtml(const std::string& text);

}  // namespace galm::io
