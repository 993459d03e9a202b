#pragma once
/// \file BatchPlan.h
/// The two ends of a batch run, shared by the local scheduler (Batch.cpp) and the MPI task
/// farm (MpiFarm.cpp): the plan (which jobs of this shard run, which an earlier run did) and
/// the finish (the summary, the totals line, the exit code).

#include <iosfwd>
#include <string>
#include <vector>

#include "batch/Batch.h"
#include "batch/Summary.h"

namespace galm::batch {

/// A batch's jobs in flight.
struct BatchPlan {
  std::string ledger;          ///< this run's (or shard's) ledger file
  std::vector<size_t> mine;    ///< this shard's jobs, in file order
  std::vector<size_t> toRun;   ///< those to run, in file order
  std::vector<Row> rows;       ///< by job index: the finished ones' rows
  std::vector<bool> finished;  ///< by job index
};

/// Makes the run folder, reads its ledgers, prints the table's header and the rows of the
/// jobs done earlier, and lists those to run.
BatchPlan planBatch(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out);

/// Records job k's end: appends its ledger line and prints its row.
void recordJob(BatchPlan& plan, const std::vector<Job>& jobs, size_t k, const Entry& e, const BatchOptions& options,
               std::ostream& out);

/// Writes the summary (unless this is one shard of several), prints the totals, and
/// returns the exit code.
int finishBatch(const BatchPlan& plan, const BatchOptions& options, std::ostream& out);

}  // namespace galm::batch
