#pragma once
/// \file PathSplits.h
/// Splits along deficient paths (thesis 12.1, the first of its local refinements): a path
/// with fewer than N edges between a wall vertex and its opposite vertex gets longer when
/// one of its edges is split (A.1). Used where the rebuild as stacked wedges leaves short
/// paths through tets it does not own: along the outline of a thin wall cut out of a thick
/// region (ThinCut.h), a path from one side's edge to the other's can run through the
/// thick part's isotropic tets beside the cut; and where thin-wall layers meet at a
/// junction or corner, lowered there to keep their cells under the dihedral bound
/// (ThinWallLayers.h). Round after round, an edge of each deficient path's shortest path is
/// split, the longest first that may be, until no path is deficient, no split is allowed or
/// the rounds run out. An interior edge is split at its midpoint; an edge on a model edge
/// or face (with `onBoundary`) at its midpoint's closest point on that entity, so that the
/// new boundary vertex lies on the CAD geometry. A split is allowed if no tet it makes has a
/// dihedral angle over `maxDihedralDeg` (or over the worst of the tets it replaces, if
/// larger), no tet around the edge is fixed and no surface triangle turns (A.1).

#include <functional>
#include <vector>

#include "common/Thresholds.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// Options of the splits along deficient paths.
struct PathSplitOptions {
  int rounds = 8;                ///< rounds of search and splits at most
  double maxDihedralDeg = kSliverDihedralDeg; ///< largest dihedral angle a split may make (degrees)
  /// Tets that must stay as they are (boundary layers): no edge of theirs is split.
  std::function<bool(mesh::Entity tet)> isFixed;
  /// The deficient paths to split (unset: all), by their start vertex.
  std::function<bool(mesh::Entity vertex)> include;
  /// Edges on model edges and faces may be split too (their new vertex projected on the
  /// entity); else interior edges only.
  bool onBoundary = false;
  /// Values by tet index (a layer index) carried to the tets a split makes, each from the
  /// tet it was cut from; resized to the tet capacity. Null: none.
  std::vector<int>* tetValues = nullptr;
};

/// What the splits did.
struct PathSplitStats {
  int rounds = 0;   ///< rounds run
  int splits = 0;   ///< edges split
  int refused = 0;  ///< splits refused by the angle bound or a fixed tet (last round)
  int left = 0;     ///< deficient paths after the last round
  /// The rounds ran out while the last one still split: more might have made paths long enough.
  bool exhausted = false;
};

/// The vertices of a shortest edge path from `from` to `to` with fewer than `limit` edges,
/// or empty if there is none (breadth-first, bounded by `limit`).
std::vector<mesh::Entity> shortPath(const mesh::Mesh& mesh, mesh::Entity from, mesh::Entity to,
                                    int limit);

/// Splits edges along the deficient paths of the search `search` in `mesh`, whose boundary
/// is classified on `model`. The search is made again each round, after the first over the
/// faces where the splits changed something only; `left` counts those faces' paths.
PathSplitStats splitDeficientPaths(mesh::Mesh& mesh, const model::Model& model,
                                   const OppositeOptions& search, const PathSplitOptions& options = {});

}  // namespace galm::thin
