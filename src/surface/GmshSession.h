#pragma once
/// \file GmshSession.h
/// Gmsh keeps process-global state (CTX::instance(), GModel::current()). All of galm's use
/// of Gmsh goes through one GmshSession at a time: the process initialises Gmsh once, and
/// each session takes a process-wide lock, starts from an empty model and clears it again
/// when it ends, so that two uses can never see each other's entities or options.

#include <memory>
#include <string>
#include <vector>

namespace galm::surface {

/// Exclusive access to Gmsh for the lifetime of the object.
class GmshSession {
 public:
  /// Initialises Gmsh on first use (quiet, no terminal output), locks it, clears the
  /// current model and restores the options galm relies on.
  GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
  /// Clears the model and releases the lock.
  ~GmshSession();

  /// Throws Error(kind Meshing) with `context` and Gmsh's last error if Gmsh logged one
  /// since the previous call (Gmsh reports most failures in its log, not by exceptions).
  void throwIfGmshFailed(const std::string& context) const;

  /// Gmsh's warnings logged since the session started (without the "Warning: " prefix).
  std::vector<std::string> takeWarnings() const;

 private:
  struct Lock;
  std::unique_ptr<Lock> lock_;
};

}  // namespace galm::surface
