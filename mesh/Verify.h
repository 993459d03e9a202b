#pragma once
/// \file Verify.h
/// verify(mesh): adjacency consistency, classification rules and geometric validity.
/// Tests end with it; the volume stage runs it before anything is written.

#include <string>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::mesh {

/// What verify() checks.
struct VerifyOptions {
  bool checkGeometry = true;  ///< positive volumes of elements (robust orient3d)
  int maxProblems = 20;       ///< stop collecting after this many problems
};

/// The result of verify(): empty `problems` means the mesh is valid.
struct VerifyReport {
  std::vector<std::string> problems;  ///< one line per problem found
  /// True if no problem was found.
  bool ok() const { return problems.empty(); }
  /// All problems, one per line (empty string when ok).
  std::string summary() const;
};

/// Checks:
/// - down/up adjacency are mutually consistent, down vertices match the local tables, no
///   two live entities have the same vertex set;
/// - classification (Def. 3.6): every entity is classified, on a model entity of equal or
///   higher dimension, and each down entity on one of lower or equal dimension (the same
///   entity when equal);
/// - topological compatibility (Def. 3.9): a face classified on a model region has exactly
///   two regions; a face has at most two regions; an edge classified on a model face has
///   exactly two faces classified on that model face; in a volume mesh, an edge inside a
///   model region has as many faces as regions (a closed ring);
/// - geometry: every tet, prism and pyramid has positive volume (exact predicates).
VerifyReport verify(const Mesh& mesh, const VerifyOptions& options = {});

}  // namespace galm::mesh
