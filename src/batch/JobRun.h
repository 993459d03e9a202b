#pragma once
/// \file JobRun.h
/// One job of a batch from start to ledger entry: its folder made afresh, `galm mesh` run as
/// its child process (ChildRun.h) with the job's outputs in the folder, its time limit kept,
/// and its end turned into a ledger entry. The local scheduler (Batch.cpp) runs several at
/// once; an MPI worker (MpiFarm.cpp) runs one at a time.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "batch/ChildRun.h"
#include "batch/JobFile.h"
#include "batch/Ledger.h"

namespace galm::batch {

/// A started job.
class JobRun {
 public:
  /// Empties the job's folder in `runDir` and starts `executable mesh ...` for it.
  JobRun(const Job& job, const std::string& runDir, const std::string& executable);
  /// Its ledger entry once it has ended (does not block); kills it at its time limit.
  std::optional<Entry> poll();
  /// Kills it (SIGTERM, or SIGKILL), for an interrupted batch.
  void kill(int signal) const { child_->kill(signal); }
  /// True once poll() has seen it end.
  bool ended() const { return ended_; }
  /// Blocks until it ends; its entry.
  Entry wait();

 private:
  const Job& job_;
  std::string folder_;
  std::unique_ptr<Child> child_;
  std::chrono::steady_clock::time_point start_;
  std::string hash_;           // its inputs when it started: an edit during the run redoes it
  std::int64_t inputsTime_ = 0;
  bool ended_ = false;
};

/// How long the batch's loops sleep between looks at their children.
inline constexpr std::chrono::milliseconds kPollInterval{20};

}  // namespace galm::batch
