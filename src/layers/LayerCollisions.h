#pragma once
/// \file LayerCollisions.h
/// Detection of boundary layers that run into each other or into the model (thesis 8.1,
/// 8.2): the exposed faces (layer tops and the model faces without layers, the faces the
/// volume mesher sees) are checked for intersections with each other. Faces that share
/// vertices meet there legitimately; anything more is a collision. Faces with the same
/// three vertices are one face of the mesh (Mesh::buildEntity finds it): the coincident
/// faces of 8.2 are merged by construction; faces that coincide with other vertices are
/// collisions.
///
/// Candidate pairs: for a whole check, CGAL's box intersection (a sweep over sorted boxes,
/// O(N log N), no tree to build); for the repair's local re-checks, a Boost.Geometry
/// R-tree of boxes that bound every position a face can take while layers are lowered
/// (built once, no updates needed: lowering keeps each top inside the prisms under it).
/// The pair tests use CGAL's exact predicates. CGAL and Boost.Geometry are confined to
/// this file's translation unit: they compile slowly.

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "common/Vec.h"

namespace galm::layers {

/// A triangle to check: its corner points and the identities of its corner nodes (equal
/// identities are the same node; distinct ones may still coincide in space, a collision).
struct CheckedTriangle {
  std::array<Vec3, 3> points;    ///< corners
  std::array<int64_t, 3> nodes;  ///< corner node identities
  /// The identities of the base vertices under its corners (a layer top: its curves' bases;
  /// the model's triangles: their own corners). A top and a model triangle with a base
  /// vertex in common meet at the wall: only their crossing counts, not their closeness.
  std::array<int64_t, 3> bases{-1, -1, -1};
  /// The distance every triangle sharing no node with this one must keep from it (a gap
  /// much thinner than the triangles around it can only be filled with folded tets); 0:
  /// only intersections count.
  double clearance = 0;
  /// True if the corner order's right-hand normal points into the cavity (layer tops);
  /// false if that side is not known (the model's faces).
  bool oriented = false;
  /// A layer top with a node on a model face without layers (a boundary growth curve,
  /// 5.6): the model face it meets along the junction, where that face is retriangulated
  /// around the layers (7.6), so its current triangles are not checked against it.
  std::array<int, 4> touchesFace{-1, -1, -1, -1};
  /// A triangle of the model: its model face (-1 for layer tops).
  int onFace = -1;
  /// A layer top: the model region its layers lie in (-1 for the model's triangles). Tops
  /// of two regions never collide: the model's faces keep the regions apart, and a top
  /// that left its region would cross one of its own region's faces first.
  int region = -1;
};

/// Pairs (i, j), i < j, of triangles that intersect other than in shared nodes and the
/// edges between them, or that share no node, face each other across the cavity (each in
/// front of the other, normals more than 60 degrees apart from parallel and the same way)
/// and are closer than the larger of their clearances; sorted, the `maxPairs` smallest if
/// there are more.
std::vector<std::pair<int, int>> findIntersectingTriangles(
    const std::vector<CheckedTriangle>& triangles, int maxPairs = 1000);

/// An axis-aligned box.
struct Box3 {
  Vec3 lo;  ///< smallest corner
  Vec3 hi;  ///< largest corner
};

/// The collision check of a fixed list of triangles that move only inside known bounds
/// (layer tops lowered towards their bases), re-checked locally after each move: the
/// index is built once over each triangle's bound, and a re-check tests only the moved
/// triangles against the others (the local queue of 8.3).
class CollisionIndex {
 public:
  /// `bound[i]` must contain every position of triangle i, grown by every clearance it
  /// can take; `active[i]` false leaves it out of every test (a collapsed top).
  CollisionIndex(std::vector<CheckedTriangle> triangles, const std::vector<Box3>& bound,
                 std::vector<char> active);
  ~CollisionIndex();
  CollisionIndex(const CollisionIndex&) = delete;
  CollisionIndex& operator=(const CollisionIndex&) = delete;

  /// Number of triangles.
  int size() const;
  /// Triangle i as it is now.
  const CheckedTriangle& triangle(int i) const;
  /// Moves triangle i (throws an internal Error if it leaves its bound).
  void update(int i, const CheckedTriangle& t, bool active);
  /// All colliding pairs, as findIntersectingTriangles (a whole check, no index used).
  std::vector<std::pair<int, int>> all(int maxPairs) const;
  /// The colliding pairs with a triangle in `moved`, sorted (i < j), at most `maxPairs`.
  std::vector<std::pair<int, int>> around(const std::vector<int>& moved, int maxPairs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace galm::layers
