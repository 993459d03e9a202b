#include "batch/MpiFarm.h"

#include <cstdlib>
#include <ostream>
#include <string>

#include "batch/BatchPlan.h"
#include "batch/JobRun.h"
#include "common/Error.h"

#ifdef GALM_HAVE_MPI
#include <mpi.h>
#endif

namespace galm::batch {

bool underMpi() {
  // Open MPI's and the PMI launchers' world size: set by mpirun for each rank.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* n = std::getenv(v); n && std::atoi(n) > 1) return true;
  return false;
}

#ifdef GALM_HAVE_MPI

namespace {

constexpr int kResultTag = 1;  // worker -> rank 0: "" (ready) or a finished job's entry
constexpr int kWorkTag = 2;    // rank 0 -> worker: a job index, or -1 (no more)

}  // namespace

int runBatchMpi(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  if (rank == 0) {
    BatchPlan plan = planBatch(jobs, options, out);
    size_t next = 0;
    for (int active = size - 1; active > 0;) {
      MPI_Status st;
      MPI_Probe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &st);
      int n = 0;
      MPI_Get_count(&st, MPI_CHAR, &n);
      std::string message(size_t(n), '\0');
      MPI_Recv(message.data(), n, MPI_CHAR, st.MPI_SOURCE, kResultTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (!message.empty()) {
        const size_t bar = message.find('|');
        const size_t k = std::stoul(message.substr(0, bar));
        if (std::optional<Entry> e = entryOfJson(message.substr(bar + 1))) recordJob(plan, jobs, k, *e, options, out);
      }
      long job = next < plan.toRun.size() ? long(plan.toRun[next++]) : -1;
      MPI_Send(&job, 1, MPI_LONG, st.MPI_SOURCE, kWorkTag, MPI_COMM_WORLD);
      if (job < 0) --active;
    }
    code = finishBatch(plan, options, out);
  } else {
    std::string message;  // empty: ready for the first job
    for (;;) {
      MPI_Send(message.data(), int(message.size()), MPI_CHAR, 0, kResultTag, MPI_COMM_WORLD);
      long job = -1;
      MPI_Recv(&job, 1, MPI_LONG, 0, kWorkTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (job < 0) break;
      const Entry e = JobRun(jobs[size_t(job)], options.runDir, options.executable).wait();
      message = std::to_string(job) + "|" + toJsonLine(e);
    }
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}

#else

int runBatchMpi(const std::vector<Job>&, const BatchOptions&, std::ostream&) {
  throw Error(ErrorKind::Usage,
              "batch: started by mpirun, but this galm was built without MPI (install libopenmpi-dev and rebuild)");
}

#endif

}  // namespace galm::batch
