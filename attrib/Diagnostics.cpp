#include "attrib/Diagnostics.h"

#include <algorithm>
#include <cstdio>

#include "common/Error.h"

namespace galm::attrib {

std::string SourceMark::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void Diagnostics::error(const SourceMark& mark, const std::string& message) {
  errorLine(mark.str() + ": " + message);
}

void Diagnostics::errorLine(const std::string& line) {
  // The same problem found again (e.g. at another face of one rule) adds nothing.
  if (std::find(errors_.begin(), errors_.end(), line) == errors_.end()) errors_.push_back(line);
}

void Diagnostics::warn(const SourceMark& mark, const std::string& message) {
  std::string line = mark.str() + ": warning: " + message;
  if (std::find(warnings_.begin(), warnings_.end(), line) == warnings_.end())
    warnings_.push_back(line);
}

void Diagnostics::throwIfErrors() const {
  if (errors_.empty()) return;
  std::string msg;
  for (size_t i = 0; i < errors_.size(); ++i) msg += (i ? "\n" : "") + errors_[i];
  throw Error(ErrorKind::Input, msg);
}

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace galm::attrib
