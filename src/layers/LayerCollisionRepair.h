#pragma once
/// \file LayerCollisionRepair.h
/// Thesis 8.3: layers whose exposed faces run into each other, into the model or closer
/// than their clearance, whose tops are flatter than their bases by over 170 degrees, or
/// whose tops fold against another exposed face across an edge (at under 10 degrees),
/// are lowered until none do. The exposed faces are checked once as a
/// whole; after each repair only the faces that moved are checked again (the local queue),
/// with a global pass at the end to confirm. Lowering thins the upper layers first (the
/// first height and the count kept), with the neighbour gradation of 6.4; where a curve can
/// be lowered no more, its top layer is pruned (6.5's rule keeps neighbours within a level).

#include <functional>
#include <set>
#include <utility>
#include <vector>

#include "common/EntityId.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthCurveRepair.h"
#include "layers/LayerCollisions.h"
#include "layers/LayerConstructs.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// What the collision repair did.
struct CollisionRepairStats {
  int changedCurves = 0;   ///< distinct curves lowered or pruned (summed over passes)
  int rounds = 0;          ///< repair rounds (each lowers the curves of the pairs found)
  int firstPairs = 0;      ///< colliding pairs of the first, whole check
  int flatTops = 0;        ///< layer tops with an angle over 170 degrees (on a base
                           ///< without one) at first: lowered too, a fill tet on one folds
  int foldedTops = 0;      ///< layer tops found folded against an exposed face across an
                           ///< edge (on bases that are not), summed over the whole checks:
                           ///< lowered too, for the same reason
  int checkedFaces = 0;    ///< exposed faces of the whole check
  int recheckedFaces = 0;  ///< faces checked again by the local re-checks, summed
  int passes = 0;          ///< calls of repairCollisions (growLayers alternates it with
                           ///< the validity repair until neither changes anything)
};

/// Repairs the collisions of the layers of `triangles` (curves as grown and repaired;
/// `topo` their adjacency). `layered`: the model face uses with layers (the others'
/// triangles are exposed model faces); `clearance`: of the layer tops, as a share of their
/// longest edge (LayerOptions). Throws Error(Meshing) naming the faces where the model's
/// own faces cross (no layer to lower).
CollisionRepairStats repairCollisions(const mesh::Mesh& mesh, const model::Model& model,
                                      std::vector<GrowthCurve>& curves,
                                      const std::vector<CurveTriangle>& triangles,
                                      const LayeredTriangles& topo,
                                      const std::set<FaceUse>& layered,
                                      const RepairOptions& repair, double clearance);

/// Exposed faces folded against each other: for every edge, the faces on it (by corner
/// identity) stand around it like the pages of a book, and the cavity in front of face a
/// (the side its right-hand normal points to) reaches the next page b turning from a
/// towards that normal; (a, b) is listed if that turn is under `maxDeg`. Faces with
/// `active[i]` false are left out. Sorted, each pair once per front face.
std::vector<std::pair<int, int>> foldedFacePairs(int count,
                                                 const std::function<const CheckedTriangle&(int)>& face,
                                                 const std::vector<char>& active, double maxDeg);

/// True if some exposed faces still collide (a whole check, as the repair's first).
bool anyCollisions(const mesh::Mesh& mesh, const model::Model& model,
                   const std::vector<GrowthCurve>& curves,
                   const std::vector<CurveTriangle>& triangles, const std::set<FaceUse>& layered,
                   double clearance);

}  // namespace galm::layers
