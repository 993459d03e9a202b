#pragma once
/// \file Batch.h
/// `galm batch`: runs a job file's jobs, each in its own child process (ChildRun.h), up to
/// `jobs` at once, with their time and memory limits; skips what an earlier run finished and
/// nothing changed since (Ledger.h); prints a table row per job as it finishes and writes the
/// run's summary (Summary.h). SIGINT and SIGTERM stop the children, keep what finished, and
/// leave no partial output: the jobs that were running lose their folders and run again next
/// time.

#include <iosfwd>
#include <string>
#include <vector>

#include "batch/JobFile.h"

namespace galm::batch {

/// How to run a batch.
struct BatchOptions {
  std::string runDir;       ///< the run's folder (created)
  std::string executable;   ///< galm's own executable, run as `EXE mesh ...` per job
  int jobs = 1;             ///< jobs at once
  bool force = false;       ///< redo jobs that are done
  int shardIndex = 1;       ///< this shard, 1-based ...
  int shardCount = 1;       ///< ... of this many: jobs k with k % count == index - 1
};

/// Exit code of a batch in which some job did not succeed (0 when all did).
inline constexpr int kSomeJobsFailed = 1;

/// The jobs at once by default: the cores, and no more than the memory holds at the largest
/// job memory limit.
int defaultParallelJobs(const std::vector<Job>& jobs);

/// Runs the jobs of this shard; the table goes to `out`. Returns 0 if every job succeeded
/// (now or in an earlier run), kSomeJobsFailed otherwise, 128 + the signal if interrupted.
int runBatch(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out);

/// Joins the ledgers of a run's shards into its summary (summary.json, summary.csv) and
/// prints the table; returns as runBatch() does. Throws Error(Input) if `runDir` has no
/// ledger.
int mergeRun(const std::string& runDir, std::ostream& out);

/// The sbatch script that runs the job file as a Slurm job array of `shards` tasks, each
/// `galm batch --shard`, and then merges the run.
std::string slurmScript(const std::string& jobFile, const std::string& runDir, int shards, const std::string& executable);

}  // namespace galm::batch
