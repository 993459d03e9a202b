#pragma once
/// \file AtomicFile.h
/// "Nothing is written to an output path unless the run succeeded": writers produce a
/// temporary file beside the target and rename it over the target only on success.

#include <string>

namespace galm {

/// A temporary path beside `target`; commit() renames it to the target, and the
/// destructor removes it if commit() was never called (an exception unwound the writer).
class AtomicFile {
 public:
  /// Prepares a temporary name ".<stem>.tmp-<pid><ext>" in the target's folder. Throws
  /// Error(Input) if the folder does not exist or is not writable.
  explicit AtomicFile(std::string target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless committed.
  ~AtomicFile();
  /// The path to write to.
  const std::string& tempPath() const { return temp_; }
  /// The final path.
  const std::string& target() const { return target_; }
  /// Renames the temporary file onto the target (atomic on one file system).
  void commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

/// Writes `text` to `path` through an AtomicFile. Throws Error(Input) if it cannot.
void writeTextAtomically(const std::string& path, const std::string& text);

}  // namespace galm
