#pragma once
/// \file QualitySwaps.h
/// Post-processing quality optimisation (thesis 13.2): edge swaps (A.4) around the tets
/// with the largest dihedral angles. A swap is kept only if the worst tet around the edge
/// gets better, and (13.2: the swaps must not undo the refinement) no new edge may join
/// vertices whose edge distances from either wall of a rebuilt body differ by more than
/// one, so that no path through the thickness gets shorter. `thicken` measures the
/// thickness again afterwards and undoes the whole pass if it still left more deficient
/// paths, a worse 99.9th-percentile dihedral angle, or a new tet over 170 degrees.

#include <functional>
#include <set>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::thin {

/// What the quality pass did.
struct QualityResult {
  int candidates = 0;  ///< tets whose largest dihedral angle exceeded the threshold
  int swaps = 0;       ///< edge swaps made
  bool undone = false; ///< the pass was undone (it left more deficient paths)
  int smoothed = 0;    ///< interior vertices moved by the smoothing after the swaps
  int over170 = 0;     ///< tets over 170 degrees before the smoothing
  int over170Left = 0; ///< tets over 170 degrees after it
};

/// Swaps edges of the tets whose largest dihedral angle exceeds `thresholdDeg`, worst tets
/// first, in up to `passes` rounds; edges on model edges or vertices are not swapped. The
/// mesh stays valid.
QualityResult swapLargeDihedrals(mesh::Mesh& mesh, double thresholdDeg, int passes = 3,
                                 const std::function<bool(mesh::Entity, mesh::Entity)>& allowNewEdge = {});

/// Edge distances through a mesh: for each wall (a set of model faces), the fewest edges
/// from every vertex to a vertex on it.
class WallDistances {
 public:
  /// Adds a wall: a breadth-first search from the vertices on `faces` (O(vertices + edges)).
  void addWall(const mesh::Mesh& mesh, const std::set<int>& faces);
  /// True if an edge between u and w would shorten no distance to any wall: their distances
  /// differ by at most one for every wall that reaches both.
  bool keepsDistances(mesh::Entity u, mesh::Entity w) const;
  /// True if no wall was added.
  bool empty() const { return walls_.empty(); }

 private:
  std::vector<std::vector<int>> walls_;  // per wall, per vertex index: distance (-1: none)
};

}  // namespace galm::thin
