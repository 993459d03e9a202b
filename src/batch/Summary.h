#pragma once
/// \file Summary.h
/// A batch run's summary: a table row per job on stdout as jobs finish, and
/// RUN_DIR/summary.json and summary.csv, with the figures of each job's report.json.

#include <optional>
#include <string>
#include <vector>

#include "batch/Ledger.h"

namespace galm::batch {

/// The figures of a job's quality report that the summary shows (absent if the report
/// does not have them).
struct Figures {
  std::optional<long> tets, prisms, pyramids;
  std::optional<double> layerCoverage;      ///< layers.totals.coverage
  std::optional<double> firstHeightShare;   ///< layers.totals.firstHeightShare
  std::optional<long> deficientPaths;       ///< thickness: paths left by the last pass
  std::optional<double> maxDihedralDeg;     ///< dihedral.max
};

/// The figures of the report at `path` (none if it is missing or does not parse).
Figures readFigures(const std::string& path);

/// One job of the summary.
struct Row {
  Entry entry;                 ///< how it ended (for a skipped job: in the earlier run)
  bool skipped = false;        ///< done in an earlier run and unchanged
  Figures figures;
  std::string folder;          ///< RUN_DIR/<name>
  std::string output;          ///< its mesh, if it has one
};

/// The table's header and separator lines.
std::string tableHeader();

/// The row of one job (one line).
std::string tableRow(const Row& row);

/// Writes RUN_DIR/summary.json ({"jobs": [...]}), summary.csv and report.html (a row per
/// job, linking to the job's own page), atomically.
void writeSummary(const std::string& runDir, const std::vector<Row>& rows);

/// The status the summary shows: skipped for a job done earlier, else how it ended.
Status shownStatus(const Row& row);

}  // namespace galm::batch
