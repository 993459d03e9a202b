#pragma once
/// \file JobFile.h
/// The job file of `galm batch` (YAML): `defaults:` and `jobs:`, validated with
/// "file:line:column: message" errors like the attribute file (attrib/Diagnostics.h). Paths
/// are relative to the job file; a job's `model:` may be a glob that expands to one job per
/// file, named after it.
///
///     defaults:                 # any `galm mesh` option, and attrib, timeout, memory
///       size: 2
///       elements: hybrid
///       timeout: 600            # seconds of wall-clock time
///       memory: 4G              # address space: K, M, G or bytes
///     jobs:
///       - name: bracket
///         model: ../samples/bracket.step
///         attrib: bracket.yaml
///         options: {size: 1.5}
///       - model: "variants/*.step"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace galm::batch {

/// One job: a model meshed by `galm mesh` with its options, in its own child process.
struct Job {
  std::string name;                           ///< its folder in the run folder
  std::string model;                          ///< absolute model path
  std::string attrib;                         ///< absolute attribute file path, or empty
  std::map<std::string, std::string> options; ///< `galm mesh` long options without "--" -> value ("" for a flag)
  double timeoutSeconds = 0;                  ///< wall-clock limit (0: none)
  std::uint64_t memoryBytes = 0;              ///< address-space limit (0: none)
};

/// What a `galm mesh` option is: nothing (not an option), a flag, or an option with a value.
enum class OptionKind { Unknown, Flag, Value };

/// The job file's jobs, in file order (a glob's files sorted by name). `optionKind` tells
/// the `galm mesh` options apart (the command line is their one source of truth). Throws
/// Error(Input) with every problem, each "file:line:column: message": an unknown key or
/// option, a missing or unreadable model or attribute file, a glob that matches nothing, a
/// bad timeout or memory, two jobs with one name.
std::vector<Job> readJobFile(const std::string& path, const std::function<OptionKind(const std::string&)>& optionKind);

/// Parses a memory size: a positive number of bytes with an optional K, M, G or T suffix
/// (powers of 1024); nothing if it is not one.
std::optional<std::uint64_t> parseMemory(const std::string& text);

/// The job's `galm mesh` arguments after the model: its options, sorted by name.
std::vector<std::string> meshArguments(const Job& job);

/// The job's output name in its folder: mesh.msh, or the extension of its `format` option
/// (`mesh` for an OpenFOAM case folder).
std::string outputName(const Job& job);

}  // namespace galm::batch
