#pragma once
/// \file ChildRun.h
/// One batch job's child process: `galm mesh` run from galm's own executable, in its own
/// process group (so that a kill reaches the children it forks, such as TetGen's), with its
/// address space limited (setrlimit) and its output in the job's log. A crash, a hang, a
/// memory blow-up or Gmsh's process-global state cannot reach the batch or the next job.

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "batch/Ledger.h"

namespace galm::batch {

/// How a child ended, as the batch records it.
struct ChildOutcome {
  Status status = Status::Failed;
  int exitCode = 0;          ///< exit code, or -signal
  std::string reason;        ///< empty when ok
  std::uint64_t peakMemoryBytes = 0;  ///< peak resident memory (getrusage's maxrss)
};

/// A running child.
class Child {
 public:
  /// Starts `argv` (argv[0] the executable) with stdout and stderr to `logPath`, under an
  /// address-space limit of `memoryBytes` (0: none). Throws Error(Internal) if fork fails.
  Child(const std::vector<std::string>& argv, const std::string& logPath, std::uint64_t memoryBytes);
  /// The outcome if it has ended (does not block): a timeout if markTimedOut() was called.
  std::optional<ChildOutcome> poll();
  /// Kills its process group with `signal`.
  void kill(int signal) const;
  /// Marks it as killed for its time limit (its end is then a timeout).
  void markTimedOut(double seconds) { timedOut_ = seconds; }
  /// True once markTimedOut() was called.
  bool timedOut() const { return timedOut_ > 0; }
  /// Its process id.
  pid_t pid() const { return pid_; }

 private:
  ChildOutcome outcomeOf(int status, std::uint64_t peak) const;

  pid_t pid_ = -1;
  std::string log_;
  std::uint64_t memory_ = 0;
  double timedOut_ = 0;
};

/// The meaning of a galm exit code ("bad input", "meshing failed", ...).
std::string meaningOfExitCode(int code);

/// The last line of the log that galm's command line wrote as its error ("galm: ..."), or
/// the log's last line; empty if there is none.
std::string lastErrorLine(const std::string& logPath);

}  // namespace galm::batch
