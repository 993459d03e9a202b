#include "batch/ChildRun.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "common/Error.h"

namespace galm::batch {

Child::Child(const std::vector<std::string>& argv, const std::string& logPath, std::uint64_t memoryBytes)
    : log_(logPath), memory_(memoryBytes) {
  // Everything the child needs is prepared before fork: after it, only async-signal-safe
  // calls until exec.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log = ::open(logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throwInput(logPath + ": cannot write the job's log");
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(log);
    throw Error(ErrorKind::Internal, std::string("batch: fork failed: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    if (memoryBytes > 0) {
      const rlimit r{rlim_t(memoryBytes), rlim_t(memoryBytes)};
      ::setrlimit(RLIMIT_AS, &r);
    }
    // The batch's own handlers must not run in the job.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(args[0], args.data());
    static const char msg[] = "galm batch: cannot run galm\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // also from the parent: no race with an early kill
  ::close(log);
}

std::optional<ChildOutcome> Child::poll() {
  int status = 0;
  rusage usage{};
  const pid_t r = ::wait4(pid_, &status, WNOHANG, &usage);
  if (r < 0 && errno == ECHILD) {  // reaped elsewhere: nothing is known of how it ended
    ChildOutcome o;
    o.status = Status::Crashed;
    o.exitCode = -1;
    o.reason = "crashed (its end was not seen)";
    return o;
  }
  if (r != pid_) return std::nullopt;
  return outcomeOf(status, std::uint64_t(usage.ru_maxrss) * 1024);
}

void Child::kill(int signal) const {
  if (pid_ > 0) ::kill(-pid_, signal);
}

ChildOutcome Child::outcomeOf(int status, std::uint64_t peak) const {
  ChildOutcome o;
  o.peakMemoryBytes = peak;
  const std::string last = lastErrorLine(log_);
  const bool allocationFailed = last.find("out of memory") != std::string::npos ||
                                last.find("bad_alloc") != std::string::npos ||
                                last.find("Cannot allocate memory") != std::string::npos ||
                                last.find("failed to map segment") != std::string::npos;
  if (timedOut_ > 0) {
    o.status = Status::Timeout;
    o.exitCode = WIFSIGNALED(status) ? -WTERMSIG(status) : WEXITSTATUS(status);
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", timedOut_);
    o.reason = std::string("timeout: killed after its limit of ") + limit + " s";
    return o;
  }
  if (WIFEXITED(status)) {
    o.exitCode = WEXITSTATUS(status);
    if (o.exitCode == 0) {
      o.status = Status::Ok;
      return o;
    }
    o.status = o.exitCode == 6 || (memory_ > 0 && allocationFailed) ? Status::OutOfMemory : Status::Failed;
    o.reason = meaningOfExitCode(o.exitCode) + (last.empty() ? "" : ": " + last);
    if (o.status == Status::OutOfMemory && memory_ > 0)
      o.reason = "out of memory (limit " + std::to_string(memory_ >> 20) + " MiB): " + o.reason;
    return o;
  }
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  o.exitCode = -sig;
  // A library that does not check malloc dies by a signal when the limit bites.
  if (memory_ > 0 && allocationFailed) {
    o.status = Status::OutOfMemory;
    o.reason = "out of memory (limit " + std::to_string(memory_ >> 20) + " MiB)";
    return o;
  }
  o.status = Status::Crashed;
  o.reason = std::string("crashed (signal ") + std::to_string(sig) + ": " + ::strsignal(sig) + ")";
  return o;
}

std::string meaningOfExitCode(int code) {
  switch (code) {
    case 0: return "ok";
    case 2: return "exit 2: bad command line";
    case 3: return "exit 3: bad input";
    case 4: return "exit 4: meshing failed";
    case 5: return "exit 5: internal error";
    case 6: return "exit 6: out of memory";
    case 127: return "exit 127: galm could not be run";
    default: return "exit " + std::to_string(code);
  }
}

std::string lastErrorLine(const std::string& logPath) {
  std::ifstream in(logPath);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("galm: ", 0) == 0 || line.rfind("galm batch: ", 0) == 0) error = line;
  }
  return error.empty() ? last : error;
}

}  // namespace galm::batch
