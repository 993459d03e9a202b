#pragma once
/// \file Diagnostics.h
/// Located messages of an attribute file: every error and warning is "file:line:column:
/// message" (1-based), collected so that a user sees all of them at once.

#include <string>
#include <vector>

namespace galm::attrib {

/// A position in an attribute file (1-based line and column; 0: unknown).
struct SourceMark {
  std::string file;  ///< the attribute file's name as given
  int line = 0;      ///< 1-based line, 0 if unknown
  int column = 0;    ///< 1-based column, 0 if unknown
  /// "file:line:column" (or "file" where the position is unknown).
  std::string str() const;
};

/// Collected errors and warnings, in the order they were found.
class Diagnostics {
 public:
  /// Records an error at `mark`.
  void error(const SourceMark& mark, const std::string& message);
  /// Records an error given as a whole line (already "file:line:column: message").
  void errorLine(const std::string& line);
  /// Records a warning at `mark`.
  void warn(const SourceMark& mark, const std::string& message);
  /// The errors, each a full line "file:line:column: message".
  const std::vector<std::string>& errors() const { return errors_; }
  /// The warnings, each a full line.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// True if any error was recorded.
  bool hasErrors() const { return !errors_.empty(); }
  /// Throws one Error(Input) whose message holds every error line (does nothing if none).
  void throwIfErrors() const;

 private:
  std::vector<std::string> errors_;
  std::vector<std::string> warnings_;
};

/// Formats a number for messages (%.6g).
std::string formatNumber(double v);

}  // namespace galm::attrib
