#pragma once
/// \file PathSplits.h
/// Splits along deficient paths (thesis 12.1, the first of its local refinements): a path
/// with fewer than N edges between a wall vertex and its opposite vertex gets longer when
/// one of its edges is split (A.1). Used where the rebuild as stacked wedges leaves short
/// paths through tets it does not own: along the outline of a thin wall cut out of a thick
/// region (ThinCut.h), a path from one side's edge to the other's can run through the
/// thick part's isotropic tets beside the cut. Round after round, the longest interior
/// edge of each deficient path's shortest path is split at its midpoint, until no path is
/// deficient, no split is allowed or the rounds run out. A split is allowed if no tet it
/// makes has a dihedral angle over `maxDihedralDeg` (or over the worst of the tets it
/// replaces, if larger) and no tet around the edge is fixed.

#include <functional>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// Options of the splits along deficient paths.
struct PathSplitOptions {
  int rounds = 8;                ///< rounds of search and splits at most
  double maxDihedralDeg = 165.0; ///< largest dihedral angle a split may make (degrees)
  /// Tets that must stay as they are (boundary layers): no edge of theirs is split.
  std::function<bool(mesh::Entity tet)> isFixed;
  /// The deficient paths to split (unset: all), by their start vertex.
  std::function<bool(mesh::Entity vertex)> include;
};

/// What the splits did.
struct PathSplitStats {
  int rounds = 0;   ///< rounds run
  int splits = 0;   ///< edges split
  int refused = 0;  ///< splits refused by the angle bound or a fixed tet (last round)
  int left = 0;     ///< deficient paths after the last round
};

/// The vertices of a shortest edge path from `from` to `to` with fewer than `limit` edges,
/// or empty if there is none (breadth-first, bounded by `limit`).
std::vector<mesh::Entity> shortPath(const mesh::Mesh& mesh, mesh::Entity from, mesh::Entity to,
                                    int limit);

/// Splits edges along the deficient paths of `search` (made again each round) in `mesh`.
PathSplitStats splitDeficientPaths(mesh::Mesh& mesh, const model::Model& model,
                                   const OppositeOptions& search, const PathSplitOptions& options = {});

}  // namespace galm::thin
