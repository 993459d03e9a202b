#pragma once
/// \file MpiFarm.h
/// `mpirun -n K galm batch JOBS.yaml`: an MPI task farm in one allocation. Rank 0 hands the
/// jobs out one at a time to ranks 1..K-1 as they become free, records each result in the
/// ledger and prints its row, and writes the summary; each worker runs its job as the local
/// batch does (JobRun.h), so a job gives the same mesh whichever way it ran. Built where CMake
/// finds MPI (Open MPI, Debian libopenmpi-dev).

#include <iosfwd>
#include <vector>

#include "batch/Batch.h"

namespace galm::batch {

/// True if this process is one of several MPI ranks started by mpirun (and galm has MPI).
bool underMpi();

/// Runs the batch as an MPI task farm (every rank calls it); returns the exit code as
/// runBatch() does (the same on every rank).
int runBatchMpi(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out);

}  // namespace galm::batch
