#include "batch/Batch.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>

#include "batch/BatchPlan.h"
#include "batch/ChildRun.h"
#include "batch/JobRun.h"
#include "batch/Ledger.h"
#include "batch/Summary.h"
#include "common/Error.h"

namespace galm::batch {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Set by SIGINT or SIGTERM while a batch runs: the signal's number.
volatile std::sig_atomic_t g_stop = 0;

void onStop(int signal) { g_stop = signal; }

// Installs the batch's SIGINT and SIGTERM handlers for its lifetime.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction a {};
    a.sa_handler = onStop;
    sigemptyset(&a.sa_mask);
    sigaction(SIGINT, &a, &oldInt_);
    sigaction(SIGTERM, &a, &oldTerm_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }

 private:
  struct sigaction oldInt_ {}, oldTerm_ {};
};

// How long an interrupted child has after SIGTERM before SIGKILL.
constexpr std::chrono::seconds kStopGrace{2};

std::string ledgerName(const BatchOptions& o) {
  return o.shardCount > 1 ? "ledger-" + std::to_string(o.shardIndex) + "-of-" + std::to_string(o.shardCount) + ".jsonl"
                          : "ledger.jsonl";
}

// Every ledger of the run (the serial one and the shards'), joined: a later line wins.
std::map<std::string, Entry> readLedgers(const std::string& runDir) {
  std::map<std::string, Entry> all;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(runDir, ec)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("ledger", 0) == 0 && f.path().extension() == ".jsonl") files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files)
    for (auto& [name, e] : readLedger(f.string())) all[name] = e;
  return all;
}

Row rowOf(const Job& job, const Entry& e, bool skipped, const std::string& runDir) {
  Row r;
  r.entry = e;
  r.skipped = skipped;
  r.folder = (fs::path(runDir) / job.name).string();
  if (e.status == Status::Ok) {
    r.output = (fs::path(r.folder) / outputName(job)).string();
    r.figures = readFigures((fs::path(r.folder) / "report.json").string());
  }
  return r;
}

int exitCodeOf(const std::vector<Row>& rows) {
  for (const Row& r : rows)
    if (r.entry.status != Status::Ok) return kSomeJobsFailed;
  return 0;
}

std::string totals(const std::vector<Row>& rows) {
  std::map<std::string, int> n;
  for (const Row& r : rows) ++n[nameOf(shownStatus(r))];
  std::string s = std::to_string(rows.size()) + " jobs:";
  for (const auto& [status, count] : n) s += " " + std::to_string(count) + " " + status + ",";
  s.pop_back();
  return s;
}

}  // namespace

int defaultParallelJobs(const std::vector<Job>& jobs) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  std::uint64_t largest = 0;
  for (const Job& j : jobs) largest = std::max(largest, j.memoryBytes);
  if (largest == 0) return cores;
  const std::uint64_t physical = std::uint64_t(::sysconf(_SC_PHYS_PAGES)) * std::uint64_t(::sysconf(_SC_PAGESIZE));
  return int(std::clamp<std::uint64_t>(physical / largest, 1, std::uint64_t(cores)));
}

BatchPlan planBatch(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out) {
  std::error_code ec;
  fs::create_directories(options.runDir, ec);
  if (ec) throwInput(options.runDir + ": cannot create the run folder (" + ec.message() + ")");
  BatchPlan plan;
  plan.ledger = (fs::path(options.runDir) / ledgerName(options)).string();
  const std::map<std::string, Entry> done = readLedgers(options.runDir);
  plan.rows.resize(jobs.size());
  plan.finished.assign(jobs.size(), false);
  out << tableHeader() << "\n" << std::flush;
  for (size_t k = 0; k < jobs.size(); ++k) {
    if (int(k % size_t(options.shardCount)) != options.shardIndex - 1) continue;
    plan.mine.push_back(k);
    if (!options.force && isDone(jobs[k], inputHash(jobs[k]), done)) {
      plan.rows[k] = rowOf(jobs[k], done.at(jobs[k].name), true, options.runDir);
      plan.finished[k] = true;
      out << tableRow(plan.rows[k]) << "\n" << std::flush;
    } else {
      plan.toRun.push_back(k);
    }
  }
  return plan;
}

void recordJob(BatchPlan& plan, const std::vector<Job>& jobs, size_t k, const Entry& e, const BatchOptions& options,
               std::ostream& out) {
  appendLedger(plan.ledger, e);
  plan.rows[k] = rowOf(jobs[k], e, false, options.runDir);
  plan.finished[k] = true;
  out << tableRow(plan.rows[k]) << "\n" << std::flush;
}

int finishBatch(const BatchPlan& plan, const BatchOptions& options, std::ostream& out) {
  std::vector<Row> shown;
  for (size_t k : plan.mine)
    if (plan.finished[k]) shown.push_back(plan.rows[k]);
  if (options.shardCount == 1) writeSummary(options.runDir, shown);
  out << totals(shown)
      << (options.shardCount == 1 ? " (" + (fs::path(options.runDir) / "summary.json").string() + ")"
                                  : std::string(" (shard ") + std::to_string(options.shardIndex) + " of " +
                                        std::to_string(options.shardCount) + "; galm batch --merge joins them)")
      << "\n" << std::flush;
  return exitCodeOf(shown);
}

int runBatch(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out) {
  BatchPlan plan = planBatch(jobs, options, out);
  std::vector<size_t> queue(plan.toRun.rbegin(), plan.toRun.rend());  // taken from the back: file order
  StopSignals signals;
  std::vector<std::pair<size_t, std::unique_ptr<JobRun>>> running;
  while ((!queue.empty() || !running.empty()) && !g_stop) {
    while (int(running.size()) < std::max(1, options.jobs) && !queue.empty() && !g_stop) {
      const size_t k = queue.back();
      queue.pop_back();
      running.emplace_back(k, std::make_unique<JobRun>(jobs[k], options.runDir, options.executable));
    }
    std::this_thread::sleep_for(kPollInterval);
    for (size_t i = 0; i < running.size();) {
      const std::optional<Entry> e = running[i].second->poll();
      if (!e || g_stop) {  // a job ended by the interrupt runs again next time
        ++i;
        continue;
      }
      recordJob(plan, jobs, running[i].first, *e, options, out);
      running.erase(running.begin() + std::ptrdiff_t(i));
    }
  }
  if (g_stop) {
    // Stop every child, wait for it, and take its folder out: no partial output.
    for (auto& [k, r] : running) r->kill(SIGTERM);
    const Clock::time_point deadline = Clock::now() + kStopGrace;
    for (auto& [k, r] : running) {
      while (!r->ended() && !r->poll()) {
        if (Clock::now() > deadline) r->kill(SIGKILL);
        std::this_thread::sleep_for(kPollInterval);
      }
      std::error_code ec;
      fs::remove_all(fs::path(options.runDir) / jobs[k].name, ec);
    }
    out << "interrupted: " << running.size() << " running job(s) stopped, " << queue.size()
        << " not started; run the batch again to finish it\n" << std::flush;
    return 128 + int(g_stop);
  }
  return finishBatch(plan, options, out);
}

int mergeRun(const std::string& runDir, std::ostream& out) {
  const std::map<std::string, Entry> all = readLedgers(runDir);
  if (all.empty()) throwInput(runDir + ": no batch ledger here (ledger*.jsonl)");
  std::vector<Row> rows;
  out << tableHeader() << "\n";
  for (const auto& [name, e] : all) {
    Row r;
    r.entry = e;
    r.folder = (fs::path(runDir) / name).string();
    if (e.status == Status::Ok) {
      for (const auto& f : fs::directory_iterator(r.folder))
        if (f.path().stem() == "mesh") r.output = f.path().string();
      r.figures = readFigures((fs::path(r.folder) / "report.json").string());
    }
    out << tableRow(r) << "\n";
    rows.push_back(std::move(r));
  }
  writeSummary(runDir, rows);
  out << totals(rows) << " (" << (fs::path(runDir) / "summary.json").string() << ")\n" << std::flush;
  return exitCodeOf(rows);
}

std::string slurmScript(const std::string& jobFile, const std::string& runDir, int shards, const std::string& executable) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# galm batch as a Slurm job array: task I of " << shards << " runs the I-th share of\n"
    << "# " << jobFile << "; the last step joins the shards' ledgers into " << runDir << "/summary.json.\n"
    << "#   sbatch this-script        (then, when the array is done: galm batch --merge " << runDir << ")\n"
    << "#SBATCH --job-name=galm-batch\n"
    << "#SBATCH --array=1-" << shards << "\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << runDir << "/slurm-%A_%a.out\n"
    << "set -euo pipefail\n"
    << "mkdir -p '" << runDir << "'\n"
    << "'" << executable << "' batch '" << jobFile << "' -o '" << runDir << "' -j 1 --shard \"${SLURM_ARRAY_TASK_ID}/"
    << shards << "\" || true\n"
    << "# The merge, once every task has ended: a dependent job, e.g.\n"
    << "#   sbatch --dependency=afterany:${SLURM_ARRAY_JOB_ID} --wrap \"'" << executable << "' batch --merge '" << runDir
    << "'\"\n";
  return s.str();
}

}  // namespace galm::batch
