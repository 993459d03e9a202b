#include "batch/JobRun.h"

#include <signal.h>

#include <filesystem>
#include <thread>

#include "common/Error.h"

namespace galm::batch {

namespace fs = std::filesystem;

namespace {

// Removes what a job that did not succeed left in its folder, but its log.
void keepOnlyLog(const fs::path& folder) {
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(folder, ec))
    if (f.path().filename() != "log.txt") fs::remove_all(f.path(), ec);
}

}  // namespace

JobRun::JobRun(const Job& job, const std::string& runDir, const std::string& executable)
    : job_(job), folder_((fs::path(runDir) / job.name).string()) {
  std::error_code ec;
  fs::remove_all(folder_, ec);  // nothing of an earlier run may pass for this one's
  fs::create_directories(folder_, ec);
  if (ec) throwInput(folder_ + ": cannot create the job's folder (" + ec.message() + ")");
  const fs::path folder(folder_);
  std::vector<std::string> argv = {executable, "mesh", job.model, "-o", (folder / outputName(job)).string(),
                                   "--report", (folder / "report.json").string(),
                                   "--report-html", (folder / "report.html").string()};
  if (!job.attrib.empty()) argv.insert(argv.end(), {"--attrib", job.attrib});
  for (const std::string& a : meshArguments(job)) argv.push_back(a);
  hash_ = inputHash(job);
  inputsTime_ = inputsTime(job);
  start_ = std::chrono::steady_clock::now();
  child_ = std::make_unique<Child>(argv, (folder / "log.txt").string(), job.memoryBytes);
}

std::optional<Entry> JobRun::poll() {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (job_.timeoutSeconds > 0 && seconds > job_.timeoutSeconds && !child_->timedOut()) {
    child_->markTimedOut(job_.timeoutSeconds);
    child_->kill(SIGKILL);
  }
  const std::optional<ChildOutcome> o = child_->poll();
  if (!o) return std::nullopt;
  ended_ = true;
  Entry e;
  e.name = job_.name;
  e.hash = hash_;
  e.status = o->status;
  e.exitCode = o->exitCode;
  e.reason = o->reason;
  e.seconds = seconds;
  e.peakMemoryBytes = o->peakMemoryBytes;
  e.timeoutSeconds = job_.timeoutSeconds;
  e.memoryBytes = job_.memoryBytes;
  e.inputsTime = inputsTime_;
  if (e.status != Status::Ok) keepOnlyLog(folder_);
  return e;
}

Entry JobRun::wait() {
  for (;;) {
    if (std::optional<Entry> e = poll()) return *e;
    std::this_thread::sleep_for(kPollInterval);
  }
}

}  // namespace galm::batch
