#pragma once
/// \file SliverRemoval.h
/// Removing bad tets left by the volume fill: TetGen cannot improve tets that lean on the
/// preserved boundary triangulation, so galm reconnects the interior around them (thesis
/// Appendix A.4): face removal (2 tets -> 3 across an interior face) and edge removal (the
/// ring of an interior edge retriangulated, 3 -> 2 included), choosing and accepting by the
/// sine of the dihedral angles (tetDihedralQuality), which is small both for flat (near 0)
/// and for folded (near 180 degree) angles.

#include <functional>
#include <limits>
#include <vector>

#include "common/Thresholds.h"
#include "mesh/Mesh.h"

namespace galm::volume {

/// Weight of the sine of an obtuse dihedral angle in tetDihedralQuality: a fold of 180 - x
/// degrees counts as bad as a flat angle of about x / 2, because a folded angle is what the
/// mesh must not have (the solver's bound is on the largest angle).
inline constexpr double kObtuseWeight = 0.5;

/// Options of sliver removal.
struct SliverOptions {
  double maxDihedralToFixDeg = 10.0;  ///< tets whose smallest dihedral angle is below this
  /// Tets whose largest dihedral angle is above this are bad too; 0: only small angles.
  double minLargeDihedralToFixDeg = kSliverDihedralDeg;
  int passes = 4;                      ///< sweeps over the bad tets (each in index order)
  double obtuseWeight = kObtuseWeight;  ///< weight of obtuse angles (tetDihedralQuality)
  /// Tets that must stay as they are (boundary-layer tets are thin by design): they are not
  /// counted as slivers and no entity of theirs is reconnected. Empty: none.
  std::function<bool(mesh::Entity tet)> isFixed;
  /// Sorted tets that include every bad one (what an earlier pass left and what changed
  /// since), so that the first list of bad tets is not found by looking at every tet;
  /// nullptr: every tet is looked at.
  const std::vector<mesh::Entity>* candidates = nullptr;
  /// Whether a tet that could not be improved is passed over until a reconnection changes
  /// something its improvement reads: the same mesh either way (false tries every bad tet
  /// in every pass, which the tests compare against).
  bool skipKnownFailures = true;
};

/// What sliver removal did.
struct SliverStats {
  int slivers = 0;  ///< bad tets (either angle bound) before the first pass
  int swaps = 0;    ///< reconnections made (face and edge removals)
  int left = 0;     ///< bad tets after the last pass
  int attempts = 0; ///< bad tets whose neighbourhood was searched for a reconnection
  std::vector<mesh::Entity> leftTets;  ///< those tets, sorted
};

/// Dihedral quality of tet (a, b, c, d) in (0, 1]: the smallest over its six dihedral
/// angles of their sine, weighted by obtuseWeight for obtuse angles; -1 if the tet is not
/// positively oriented (exact predicate). Where the quality is at most `above` (> 0), it may
/// stop early and return 0 (for searches that only take a better one): negative still
/// means exactly that the tet is inverted.
double tetDihedralQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                          double obtuseWeight = kObtuseWeight,
                          double above = -std::numeric_limits<double>::infinity());

/// Reconnects the interior of model regions (never a model face or edge: the boundary
/// triangulation is kept) around tets whose smallest dihedral angle is below the first
/// bound or whose largest is above the second, accepting only changes that raise the
/// smallest dihedral sine of the tets they replace. Deterministic.
SliverStats removeSlivers(mesh::Mesh& mesh, const SliverOptions& options = {});

}  // namespace galm::volume
