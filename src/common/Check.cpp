#include "common/Check.h"

#include "common/Error.h"

namespace galm::detail {

void failCheck(const char* condition, const char* file, int line, const std::string& message) {
  throw Error(ErrorKind::Internal, std::string("internal error: check '") + condition +
                                       "' failed at " + file + ":" + std::to_string(line) +
                                       (message.empty() ? "" : ": " + message));
}

}  // namespace galm::detail
