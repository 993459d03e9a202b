#include "batch/Summary.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/AtomicFile.h"
#include "io/HtmlReport.h"

namespace galm::batch {

namespace {

template <class T>
std::string text(const std::optional<T>& v, const char* format, double scale = 1.0) {
  if (!v) return "-";
  char b[64];
  std::snprintf(b, sizeof b, format, double(*v) * scale);
  return b;
}

std::string memoryText(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f MiB", double(bytes) / (1024.0 * 1024.0));
  return b;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

template <class T>
nlohmann::json orNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The run's page: a row per job, its name linking to the job's own report page.
std::string indexHtml(const std::vector<Row>& rows) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>galm batch</title>\n"
       "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}td,th{border:1px solid #bbb;"
       "padding:2px 6px;text-align:right}th{background:#eee}td:first-child,td.status,td.reason{text-align:left}"
       ".ok{color:#060}.bad{color:#b00}td{white-space:nowrap}td.reason{white-space:normal;max-width:28em}</style></head><body>\n<h1>galm batch: "
    << rows.size() << " jobs</h1>\n<table class=\"jobs\"><tr><th>job</th><th>status</th><th>tets</th><th>prisms</th>"
       "<th>layer coverage</th><th>first height</th><th>deficient paths</th><th>largest dihedral</th><th>time</th>"
       "<th>peak memory</th><th>reason</th></tr>\n";
  for (const Row& r : rows) {
    const Figures& f = r.figures;
    const bool ok = r.entry.status == Status::Ok;
    const std::string page = r.entry.name + "/report.html";
    h << "<tr class=\"job-row\"><td>"
      << (ok ? "<a href=\"" + io::escapeHtml(page) + "\">" + io::escapeHtml(r.entry.name) + "</a>" : io::escapeHtml(r.entry.name))
      << "</td><td class=\"status " << (ok ? "ok" : "bad") << "\">" << nameOf(shownStatus(r)) << "</td><td>"
      << text(f.tets, "%.0f") << "</td><td>" << text(f.prisms, "%.0f") << "</td><td>" << text(f.layerCoverage, "%.1f%%", 100)
      << "</td><td>" << text(f.firstHeightShare, "%.1f%%", 100) << "</td><td>" << text(f.deficientPaths, "%.0f")
      << "</td><td>" << text(f.maxDihedralDeg, "%.2f") << "</td><td>" << text(std::optional<double>(r.entry.seconds), "%.1f s")
      << "</td><td>" << memoryText(r.entry.peakMemoryBytes) << "</td><td class=\"reason\">" << io::escapeHtml(r.entry.reason)
      << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

}  // namespace

Figures readFigures(const std::string& path) {
  Figures f;
  std::ifstream in(path);
  if (!in) return f;
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return f;
  if (j.contains("counts")) {
    const auto& c = j["counts"];
    if (c.contains("tet")) f.tets = c["tet"].get<long>();
    if (c.contains("prism")) f.prisms = c["prism"].get<long>();
    if (c.contains("pyramid")) f.pyramids = c["pyramid"].get<long>();
  }
  if (j.contains("dihedral") && j["dihedral"].contains("max") && j["dihedral"]["max"].is_number())
    f.maxDihedralDeg = j["dihedral"]["max"].get<double>();
  if (j.contains("layers") && j["layers"].contains("totals")) {
    const auto& t = j["layers"]["totals"];
    if (t.contains("coverage")) f.layerCoverage = t["coverage"].get<double>();
    if (t.contains("firstHeightShare")) f.firstHeightShare = t["firstHeightShare"].get<double>();
  }
  if (j.contains("thickness") && j["thickness"].is_array() && !j["thickness"].empty()) {
    const auto& last = j["thickness"].back();
    if (last.contains("after") && last["after"].contains("deficientPaths"))
      f.deficientPaths = last["after"]["deficientPaths"].get<long>();
  }
  return f;
}

Status shownStatus(const Row& row) { return row.skipped ? Status::Skipped : row.entry.status; }

std::string tableHeader() {
  char b[256];
  std::snprintf(b, sizeof b, "%-24s %-13s %10s %9s %9s %9s %8s %9s %10s", "job", "status", "tets",
                "layers", "first h", "deficient", "max dih", "time", "peak mem");
  return std::string(b) + "\n" + std::string(109, '-');
}

std::string tableRow(const Row& r) {
  char b[512];
  const std::string status = r.skipped ? std::string("skipped (") + nameOf(r.entry.status) + ")" : nameOf(r.entry.status);
  std::snprintf(b, sizeof b, "%-24s %-13s %10s %9s %9s %9s %8s %8.1fs %10s", r.entry.name.c_str(),
                status.c_str(), text(r.figures.tets, "%.0f").c_str(),
                text(r.figures.layerCoverage, "%.1f%%", 100).c_str(),
                text(r.figures.firstHeightShare, "%.1f%%", 100).c_str(),
                text(r.figures.deficientPaths, "%.0f").c_str(), text(r.figures.maxDihedralDeg, "%.1f").c_str(),
                r.entry.seconds, memoryText(r.entry.peakMemoryBytes).c_str());
  std::string line = b;
  if (r.entry.status != Status::Ok && !r.entry.reason.empty()) line += "\n    " + r.entry.reason;
  return line;
}

void writeSummary(const std::string& runDir, const std::vector<Row>& rows) {
  nlohmann::json jobs = nlohmann::json::array();
  std::string table = "name,status,exit_code,reason,tets,prisms,pyramids,layer_coverage,first_height_share,"
                      "deficient_paths,max_dihedral_deg,seconds,peak_memory_bytes,output\n";
  for (const Row& r : rows) {
    const Figures& f = r.figures;
    nlohmann::json j = {{"name", r.entry.name},
                        {"status", nameOf(shownStatus(r))},
                        {"exit_code", r.entry.exitCode},
                        {"reason", r.entry.reason},
                        {"tets", orNull(f.tets)},
                        {"prisms", orNull(f.prisms)},
                        {"pyramids", orNull(f.pyramids)},
                        {"layer_coverage", orNull(f.layerCoverage)},
                        {"first_height_share", orNull(f.firstHeightShare)},
                        {"deficient_paths", orNull(f.deficientPaths)},
                        {"max_dihedral_deg", orNull(f.maxDihedralDeg)},
                        {"seconds", r.entry.seconds},
                        {"peak_memory_bytes", r.entry.peakMemoryBytes},
                        {"output", r.output},
                        {"folder", r.folder}};
    if (r.skipped) j["previous_status"] = nameOf(r.entry.status);
    jobs.push_back(j);
    auto num = [](const auto& v) { return v ? nlohmann::json(*v).dump() : std::string(); };
    table += csv(r.entry.name) + "," + nameOf(shownStatus(r)) + "," + std::to_string(r.entry.exitCode) + "," +
             csv(r.entry.reason) + "," + num(f.tets) + "," + num(f.prisms) + "," + num(f.pyramids) + "," +
             num(f.layerCoverage) + "," + num(f.firstHeightShare) + "," + num(f.deficientPaths) + "," +
             num(f.maxDihedralDeg) + "," + nlohmann::json(r.entry.seconds).dump() + "," +
             std::to_string(r.entry.peakMemoryBytes) + "," + csv(r.output) + "\n";
  }
  writeTextAtomically(runDir + "/summary.json", nlohmann::json{{"jobs", jobs}}.dump(2) + "\n");
  writeTextAtomically(runDir + "/report.html", indexHtml(rows));
  writeTextAtomically(runDir + "/summary.csv", table);
}

}  // namespace galm::batch
