#pragma once
/// \file Ledger.h
/// A batch run's ledger: one JSON line per finished job, appended (and synced) as each job
/// ends, so that an interrupted run keeps what it finished. A job whose inputs hash the same
/// as its line's is done: running the batch again skips it (unless it failed on a limit that
/// has changed since).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "batch/JobFile.h"

namespace galm::batch {

/// How a job ended.
enum class Status { Ok, Failed, Timeout, OutOfMemory, Crashed, Skipped };

/// The summary's name of a status: ok, failed, timeout, out-of-memory, crashed, skipped.
const char* nameOf(Status s);

/// The status of a name (nameOf's inverse); Failed for an unknown one.
Status statusOf(const std::string& name);

/// One finished job, as the ledger keeps it.
struct Entry {
  std::string name;          ///< the job's name
  std::string hash;          ///< inputHash() of the job when it ran
  Status status = Status::Failed;
  int exitCode = 0;          ///< the child's exit code (-signal if killed)
  std::string reason;        ///< why it is not ok: the exit code's meaning, the signal, the limit
  double seconds = 0;        ///< wall-clock time
  std::uint64_t peakMemoryBytes = 0;  ///< the child's peak resident memory
  double timeoutSeconds = 0; ///< its limits when it ran
  std::uint64_t memoryBytes = 0;
  std::int64_t inputsTime = 0; ///< inputsTime() of the job when it ran
};

/// The latest modification time (ns since the epoch) of the job's model and attribute
/// files: a touched input redoes its job, as make would, even with the same bytes.
std::int64_t inputsTime(const Job& job);

/// SHA-256 (hex) of what decides a job's mesh: the model file's bytes, the attribute file's,
/// its options and galm's version.
std::string inputHash(const Job& job);

/// The entries of a ledger file by job name (a later line wins); empty if it does not exist.
/// Lines that do not parse (a run killed while writing one) are ignored.
std::map<std::string, Entry> readLedger(const std::string& path);

/// `e` as one line of JSON (the ledger's format, also an MPI worker's report).
std::string toJsonLine(const Entry& e);

/// The entry of one line of JSON; nothing if it does not parse.
std::optional<Entry> entryOfJson(const std::string& line);

/// Appends `e` as one line to the ledger at `path` and syncs it to disk.
void appendLedger(const std::string& path, const Entry& e);

/// True if `job` need not run again: `done` holds an entry with its hash and inputs' time
/// that is ok, or that failed with the same limits.
bool isDone(const Job& job, const std::string& hash, const std::map<std::string, Entry>& done);

}  // namespace galm::batch
