#include "common/Error.h"

namespace galm {

int exitCodeOf(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Usage: return 2;
    case ErrorKind::Input: return 3;
    case ErrorKind::Meshing: return 4;
    case ErrorKind::Internal: return 5;
  }
  return 5;
}

const char* nameOf(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Usage: return "usage";
    case ErrorKind::Input: return "input";
    case ErrorKind::Meshing: return "meshing";
    case ErrorKind::Internal: return "internal";
  }
  return "internal";
}

Error::Error(ErrorKind kind, const std::string& message)
    : std::runtime_error(message), kind_(kind) {}

void throwInput(const std::string& message) { throw Error(ErrorKind::Input, message); }
void throwMeshing(const std::string& message) { throw Error(ErrorKind::Meshing, message); }

}  // namespace galm
