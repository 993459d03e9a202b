#pragma once
/// \file QualitySwaps.h
/// Post-processing quality optimisation (thesis 13.2): edge swaps (A.4) around the tets
/// with the largest dihedral angles. A swap is kept only if the worst tet around the edge
/// gets better; `thicken` measures the thickness again afterwards and undoes the whole pass
/// if it left more deficient paths (a swap may add an edge that cuts across the thickness),
/// a worse 99.9th-percentile dihedral angle, or a new tet over 170 degrees.

#include "mesh/Mesh.h"

namespace galm::thin {

/// What the quality pass did.
struct QualityResult {
  int candidates = 0;  ///< tets whose largest dihedral angle exceeded the threshold
  int swaps = 0;       ///< edge swaps made
  bool undone = false; ///< the pass was undone (it left more deficient paths)
};

/// Swaps edges of the tets whose largest dihedral angle exceeds `thresholdDeg`, worst tets
/// first, in up to `passes` rounds; edges on model edges or vertices are not swapped. The
/// mesh stays valid.
QualityResult swapLargeDihedrals(mesh::Mesh& mesh, double thresholdDeg, int passes = 3);

}  // namespace galm::thin
