#pragma once
/// \file Error.h
/// The project's one exception type. Errors that a user or an input file can cause carry a
/// kind (which maps to the command line's exit code) and a context string (file, line, model
/// entity, stage). Third-party failures are caught at their adapter and rethrown as Error.

#include <stdexcept>
#include <string>

namespace galm {

/// What went wrong, from the user's point of view; each kind has its own exit code.
enum class ErrorKind {
  Usage,     ///< bad command line (exit 2)
  Input,     ///< missing, empty, corrupt or unsupported input file or attribute (exit 3)
  Meshing,   ///< the input is fine but a meshing stage failed (exit 4)
  Internal,  ///< a broken invariant: a bug in galm (exit 5)
};

/// Exit code of the command line for an error kind (0 is success).
int exitCodeOf(ErrorKind kind);

/// Human-readable name of an error kind ("usage", "input", ...).
const char* nameOf(ErrorKind kind);

/// The exception every galm library throws.
class Error : public std::runtime_error {
 public:
  /// An error of `kind`; `message` is one line naming the file/entity and the cause.
  Error(ErrorKind kind, const std::string& message);
  /// The kind given at construction.
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Throws an Input error.
[[noreturn]] void throwInput(const std::string& message);
/// Throws a Meshing error.
[[noreturn]] void throwMeshing(const std::string& message);

}  // namespace galm
