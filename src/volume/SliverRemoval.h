#pragma once
/// \file SliverRemoval.h
/// Removing slivers left by the volume fill: TetGen cannot improve tets that lean on the
/// preserved boundary triangulation, so galm swaps their interior edges (thesis Appendix
/// A.4) where the best retriangulation of the edge's ring has a better worst tet.

#include <functional>

#include "mesh/Mesh.h"

namespace galm::volume {

/// Options of sliver removal.
struct SliverOptions {
  double maxDihedralToFixDeg = 10.0;  ///< tets whose smallest dihedral angle is below this
  int passes = 3;                      ///< sweeps over the mesh (each in index order)
  /// Tets that must stay as they are (boundary-layer tets are thin by design): they are not
  /// counted as slivers and no edge of theirs is swapped. Empty: none.
  std::function<bool(mesh::Entity tet)> isFixed;
};

/// What sliver removal did.
struct SliverStats {
  int slivers = 0;  ///< tets below the angle before the first pass
  int swaps = 0;    ///< edge swaps made
  int left = 0;     ///< tets below the angle after the last pass
};

/// Swaps edges inside model regions (never on model faces or edges: the boundary
/// triangulation is kept) around tets whose smallest dihedral angle is below the
/// threshold, accepting only swaps that raise the worst tet quality. Deterministic.
SliverStats removeSlivers(mesh::Mesh& mesh, const SliverOptions& options = {});

}  // namespace galm::volume
