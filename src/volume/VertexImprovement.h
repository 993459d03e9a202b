#pragma once
/// \file VertexImprovement.h
/// Removing folded tets (a dihedral angle near 180 degrees) that reconnection cannot fix,
/// by moving and by inserting interior vertices. A fill whose boundary is kept exactly
/// (boundary vertices may not move, no Steiner point on it) leaves folds against it: two
/// kept triangles meeting at a crease of nearly 180 degrees, a kept triangle facing a
/// vertex just off its plane, or TetGen's interior vertices placed badly between them.
/// - Smoothing: an interior vertex of a folded tet moves to the position that maximises
///   the worst quality of its star (optimisation-based smoothing, Freitag and Ollivier).
/// - Insertion: a new interior vertex is placed off the kept triangles and the cavity of
///   the tets it would make bad is retetrahedralised as its star (the region split of
///   Appendix A generalised to a cavity; Klingner and Shewchuk's cavity insertion).
/// - Kept face split: beside boundary layers, where neither helps because the folded tet is
///   a cap whose apex (a layer node, or a vertex squeezed between the layers and a face) is
///   held over a triangle on a model face, that triangle is split at the apex's foot on the
///   CAD face (A.2), with the tets on both its sides.
/// The quality is tetDihedralQuality with obtuse angles weighted for folds.

#include <functional>
#include <limits>
#include <vector>

#include "common/Thresholds.h"
#include "mesh/Mesh.h"
#include "volume/FlatTriangles.h"

namespace galm::volume {

/// Options of vertex improvement.
struct VertexImprovementOptions {
  /// Tets whose largest dihedral angle is above this are improved; 0: none.
  double minLargeDihedralToFixDeg = kFillMaxDihedralDeg;
  int passes = 12;  ///< sweeps over the bad tets (each in index order); stops when one changes nothing
  /// Also insert vertices where smoothing is not enough (false: smoothing only, which keeps
  /// the mesh's edges, so no edge path changes).
  bool insertVertices = true;
  /// Tets that must stay as they are (boundary-layer tets): never changed, and their
  /// vertices never move.
  std::function<bool(mesh::Entity tet)> isFixed;
  /// The model's geometry for kept face splits; empty: model faces are never split.
  ClosestPointFn closestPoint;
  /// A kept face split may not make a model-face triangle with a corner angle above this.
  double maxSplitTriangleAngleDeg = kFlatTriangleAngleDeg;
  /// Sorted tets that include every bad one, so that the first list of bad tets is not
  /// found by looking at every tet; nullptr: every tet is looked at.
  const std::vector<mesh::Entity>* candidates = nullptr;
};

/// What vertex improvement did.
struct VertexImprovementStats {
  int bad = 0;       ///< tets above the angle bound before the first pass
  int moved = 0;     ///< interior vertices moved
  int inserted = 0;  ///< vertices inserted
  int splitFaces = 0;  ///< model-face triangles split under a cap
  int left = 0;      ///< tets above the bound after the last pass
  /// Of those left, the tets with a kept triangle that itself has an angle above the
  /// bound: no interior change can fix them (the boundary triangulation must change).
  int leftOnFlatBoundaryTriangles = 0;
  std::vector<mesh::Entity> leftTets;  ///< the tets left above the bound, sorted
  /// Sorted: every live tet that was made or changed shape (all its vertices' tets), unless
  /// changedAll (a kept face split, whose changes are not tracked).
  std::vector<mesh::Entity> changed;
  bool changedAll = false;  ///< see `changed`
};

/// Quality that vertex improvement maximises: tetDihedralQuality with obtuse angles
/// weighted so that a fold of 175 degrees counts as bad as a flat angle of 0.6 degrees
/// (flat angles next to thin kept triangles are unavoidable and must not block a fix).
/// With `above`: as tetDihedralQuality's.
double foldQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                   double above = -std::numeric_limits<double>::infinity());

/// The obtuse weight of foldQuality (see tetDihedralQuality).
inline constexpr double kFoldWeight = 0.125;

/// For each free tet above the angle bound: first its interior vertices are smoothed,
/// then, if still bad, a vertex is inserted in the best cavity found from a few starting
/// positions (never across a model face or a fixed tet), then, if still bad and
/// options.closestPoint and options.isFixed are set, a model-face triangle of the tet is
/// split under its opposite vertex where that is interior (only if no fixed tet is on the
/// triangle); each change is made only if it raises the worst foldQuality of the tets it
/// replaces. Interior vertices the cavity encloses are removed. A tet that a pass could
/// not change is only smoothed in later passes while it and its neighbours stay the same.
/// Deterministic.
VertexImprovementStats improveByVertices(mesh::Mesh& mesh,
                                         const VertexImprovementOptions& options = {});

}  // namespace galm::volume
