#pragma once
/// \file Version.h
/// galm's version: `galm --version` prints it, batch ledgers hash it (a new version redoes
/// every job).

namespace galm {

/// The version string, "MAJOR.MINOR.PATCH".
inline constexpr const char* kVersion = "0.1.0";

}  // namespace galm
