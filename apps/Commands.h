#pragma once
/// \file Commands.h
/// The subcommands of the `galm` command line. Each registers its options on a CLI11 app and
/// returns the code to run once the line is parsed.

#include <CLI/CLI.hpp>

#include <functional>

namespace galm::apps {

/// A parsed subcommand, ready to run; returns the process exit code.
using Command = std::function<int()>;

/// `galm mesh INPUT -o OUT [--size H] [--format msh|vtu] ...`.
Command addMeshCommand(CLI::App& app);

/// `galm attrib MODEL ATTRIB [--json]`.
Command addAttribCommand(CLI::App& app);

/// `galm check MESH [--json]`.
Command addCheckCommand(CLI::App& app);

/// `galm batch JOBS.yaml [-o RUN_DIR] [-j N] [--force] [--shard I/N]`, `--merge RUN`, `--slurm N`.
Command addBatchCommand(CLI::App& app);

/// `galm thicken MESH --model CAD --through N -o OUT [--report R]`.
Command addThickenCommand(CLI::App& app);

/// The model file the running command works on ("" if none yet), for the last-resort
/// report of a failure that cannot be caught (main.cpp).
std::string currentInput();

}  // namespace galm::apps
