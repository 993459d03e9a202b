#pragma once
/// \file LayerCollisions.h
/// Detection of boundary layers that run into each other or into the model (thesis 8.1):
/// the exposed faces (layer tops and the model faces without layers, the faces the volume
/// mesher sees) are checked for intersections with each other. Faces that share vertices
/// meet there legitimately; anything more is a collision. The repair of chapter 8 (local
/// shrinking, then deletion) is built on this; until then a collision is an error.
///
/// CGAL (box intersection for the candidate pairs, exact predicates for the triangle
/// tests) is confined to this file's translation unit: it compiles slowly.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/Vec.h"

namespace galm::layers {

/// A triangle to check: its corner points and the identities of its corner nodes (equal
/// identities are the same node; distinct ones may still coincide in space, a collision).
struct CheckedTriangle {
  std::array<Vec3, 3> points;    ///< corners
  std::array<int64_t, 3> nodes;  ///< corner node identities
  /// The distance every triangle sharing no node with this one must keep from it (a gap
  /// much thinner than the triangles around it can only be filled with folded tets); 0:
  /// only intersections count.
  double clearance = 0;
  /// True if the corner order's right-hand normal points into the cavity (layer tops);
  /// false if that side is not known (the model's faces).
  bool oriented = false;
};

/// Pairs (i, j), i < j, of triangles that intersect other than in shared nodes and the
/// edges between them, or that share no node, face each other across the cavity (each in
/// front of the other, normals more than 60 degrees apart from parallel and the same way)
/// and are closer than the larger of their clearances; sorted, at most `maxPairs` (the
/// search stops there).
std::vector<std::pair<int, int>> findIntersectingTriangles(
    const std::vector<CheckedTriangle>& triangles, int maxPairs = 1000);

}  // namespace galm::layers
