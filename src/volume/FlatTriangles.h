#pragma once
/// \file FlatTriangles.h
/// Repairing flat boundary triangles before the volume fill. A triangle with a corner angle
/// near 180 degrees forces every tet on it to have a dihedral angle near 180 (at the edge
/// from that corner to the tet's fourth vertex), and the fill keeps the boundary
/// triangulation, so nothing after it can remove such a tet. The triangles that may change
/// (on model faces, with no element on either side yet: no boundary layer there) have
/// their long edge swapped within the model face, or split at the foot of the flat corner
/// with the new vertex projected onto the CAD edge or face.

#include <functional>
#include <vector>

#include "common/Thresholds.h"
#include "mesh/Mesh.h"

namespace galm::volume {

/// The closest point of model edge or face `on` (dim 1 or 2) to `x`: writes the point and
/// its parameters on `on` and returns true, or returns false if the query failed.
using ClosestPointFn = std::function<bool(EntityId on, const Vec3& x, Vec3& point, Vec2& param)>;

/// Options of the flat triangle repair.
struct FlatTriangleOptions {
  double maxAngleDeg = kFlatTriangleAngleDeg;  ///< triangles with a corner angle above this are repaired; 0: off
  int passes = 4;              ///< sweeps over the remaining flat triangles
  /// The model's geometry for edge splits; empty: long edges are only swapped.
  ClosestPointFn closestPoint;
};

/// What the repair did.
struct FlatTriangleStats {
  int flat = 0;    ///< changeable triangles above the angle before the first pass
  int swaps = 0;   ///< edge swaps within a model face
  int splits = 0;  ///< edge splits (new vertices on model edges or faces)
  int left = 0;    ///< changeable triangles above the angle after the last pass
};

/// Largest corner angle of triangle (a, b, c) in degrees.
double maxTriangleAngleDeg(const Vec3& a, const Vec3& b, const Vec3& c);

/// Repairs the flat triangles among `changeable` (triangles classified on model faces with
/// no element attached; an edge is changed only if every triangle on it is changeable).
/// Swaps and splits keep each triangle's classification and orientation. On return
/// `changeable` lists the live changeable triangles (replaced ones removed, new ones
/// added). A change is made only if it lowers the largest corner angle of the triangles
/// it replaces. Deterministic.
FlatTriangleStats repairFlatTriangles(mesh::Mesh& mesh, std::vector<mesh::Entity>& changeable,
                                      const FlatTriangleOptions& options);

}  // namespace galm::volume
