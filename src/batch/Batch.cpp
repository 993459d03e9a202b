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

#include "batch/ChildRun.h"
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

// How long the poll loop sleeps between looks at its children.
constexpr std::chrono::milliseconds kPollInterval{20};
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

// Removes what a job that did not succeed left in its folder, but its log.
void keepOnlyLog(const fs::path& folder) {
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(folder, ec))
    if (f.path().filename() != "log.txt") fs::remove_all(f.path(), ec);
}

struct Running {
  size_t job;
  std::unique_ptr<Child> child;
  Clock::time_point start;
  bool reaped = false;  // ended while the batch was being interrupted
  std::string hash;     // its inputs when it started
  std::int64_t inputsTime = 0;
};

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

int runBatch(const std::vector<Job>& jobs, const BatchOptions& options, std::ostream& out) {
  std::error_code ec;
  fs::create_directories(options.runDir, ec);
  if (ec) throwInput(options.runDir + ": cannot create the run folder (" + ec.message() + ")");
  const std::string ledger = (fs::path(options.runDir) / ledgerName(options)).string();
  const std::map<std::string, Entry> done = readLedgers(options.runDir);

  std::vector<size_t> mine;  // this shard's jobs, in file order
  for (size_t k = 0; k < jobs.size(); ++k)
    if (int(k % size_t(options.shardCount)) == options.shardIndex - 1) mine.push_back(k);
  std::vector<Row> rows(jobs.size());
  std::vector<bool> finished(jobs.size(), false);
  std::vector<size_t> queue;
  out << tableHeader() << "\n" << std::flush;
  for (size_t k : mine) {
    const std::string hash = inputHash(jobs[k]);
    if (!options.force && isDone(jobs[k], hash, done)) {
      rows[k] = rowOf(jobs[k], done.at(jobs[k].name), true, options.runDir);
      finished[k] = true;
      out << tableRow(rows[k]) << "\n" << std::flush;
    } else {
      queue.push_back(k);
    }
  }
  std::reverse(queue.begin(), queue.end());  // taken from the back: file order

  StopSignals signals;
  std::vector<Running> running;
  while ((!queue.empty() || !running.empty()) && !g_stop) {
    while (int(running.size()) < std::max(1, options.jobs) && !queue.empty() && !g_stop) {
      const size_t k = queue.back();
      queue.pop_back();
      const Job& job = jobs[k];
      const fs::path folder = fs::path(options.runDir) / job.name;
      fs::remove_all(folder, ec);  // nothing of an earlier run may pass for this one's
      fs::create_directories(folder, ec);
      if (ec) throwInput(folder.string() + ": cannot create the job's folder (" + ec.message() + ")");
      std::vector<std::string> argv = {options.executable, "mesh", job.model, "-o", (folder / outputName(job)).string(),
                                       "--report", (folder / "report.json").string()};
      if (!job.attrib.empty()) argv.insert(argv.end(), {"--attrib", job.attrib});
      for (const std::string& a : meshArguments(job)) argv.push_back(a);
      // The inputs as they are when it starts: an edit during the run redoes it next time.
      const std::string hash = inputHash(job);
      const std::int64_t time = inputsTime(job);
      running.push_back(Running{k, std::make_unique<Child>(argv, (folder / "log.txt").string(), job.memoryBytes),
                                Clock::now(), false, hash, time});
    }
    std::this_thread::sleep_for(kPollInterval);
    for (size_t i = 0; i < running.size();) {
      Running& r = running[i];
      const Job& job = jobs[r.job];
      const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
      if (job.timeoutSeconds > 0 && seconds > job.timeoutSeconds && !r.child->timedOut()) {
        r.child->markTimedOut(job.timeoutSeconds);
        r.child->kill(SIGKILL);
      }
      const std::optional<ChildOutcome> o = r.child->poll();
      if (!o || g_stop) {  // a job ended by the interrupt runs again next time
        r.reaped = r.reaped || o.has_value();
        ++i;
        continue;
      }
      Entry e;
      e.name = job.name;
      e.hash = r.hash;
      e.status = o->status;
      e.exitCode = o->exitCode;
      e.reason = o->reason;
      e.seconds = seconds;
      e.peakMemoryBytes = o->peakMemoryBytes;
      e.timeoutSeconds = job.timeoutSeconds;
      e.memoryBytes = job.memoryBytes;
      e.inputsTime = r.inputsTime;
      if (e.status != Status::Ok) keepOnlyLog(fs::path(options.runDir) / job.name);
      appendLedger(ledger, e);
      rows[r.job] = rowOf(job, e, false, options.runDir);
      finished[r.job] = true;
      out << tableRow(rows[r.job]) << "\n" << std::flush;
      running.erase(running.begin() + std::ptrdiff_t(i));
    }
  }
  if (g_stop) {
    // Stop every child, wait for it, and take its folder out: no partial output.
    for (Running& r : running) r.child->kill(SIGTERM);
    const Clock::time_point deadline = Clock::now() + kStopGrace;
    for (Running& r : running) {
      while (!r.reaped && !r.child->poll()) {
        if (Clock::now() > deadline) r.child->kill(SIGKILL);
        std::this_thread::sleep_for(kPollInterval);
      }
      fs::remove_all(fs::path(options.runDir) / jobs[r.job].name, ec);
    }
    out << "interrupted: " << running.size() << " running job(s) stopped, " << queue.size()
        << " not started; run the batch again to finish it\n" << std::flush;
    return 128 + int(g_stop);
  }
  std::vector<Row> shown;
  for (size_t k : mine)
    if (finished[k]) shown.push_back(rows[k]);
  if (options.shardCount == 1) writeSummary(options.runDir, shown);
  out << totals(shown)
      << (options.shardCount == 1 ? " (" + (fs::path(options.runDir) / "summary.json").string() + ")"
                                  : std::string(" (shard ") + std::to_string(options.shardIndex) + " of " +
                                        std::to_string(options.shardCount) + "; galm batch --merge joins them)")
      << "\n" << std::flush;
  return exitCodeOf(shown);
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
