#pragma once
/// \file GrowthDirection.h
/// Direction of a straight interior growth curve from the unit normals of the mesh face uses
/// that share it (thesis 5.3, 5.7). A node on the growth curve is *visible* from a face use
/// when the tet formed by the face and the node has positive volume, i.e. when the direction
/// makes a positive dot product with the face use's normal. The thesis takes the average
/// normal (5.7); the "most visible" direction of its reference [54] maximises the smallest
/// such dot product instead, which is what the prisms' validity (6.2.3) depends on.

#include <span>

#include "common/Vec.h"

namespace galm::layers {

/// A growth direction and how well every face use sees it.
struct GrowthDirection {
  Vec3 direction = Vec3::Zero();  ///< unit direction of the growth curve
  double minDot = -1.0;           ///< min_i direction . n_i (cosine of the worst angle)
  bool visible = false;           ///< minDot > 0: every face use sees the growth curve
};

/// Options of the max-min growth direction.
struct GrowthDirectionOptions {
  /// Two candidate directions whose min dot products differ by less than this are tied;
  /// the tie goes to the one closer to the average normal (so symmetric sets give the
  /// symmetric answer rather than an arbitrary one).
  double tieTolerance = 1e-12;
};

/// The unit direction d maximising min_i d . n_i over |d| = 1 for unit face-use normals n_i
/// (the most visible direction). Exact for the small sets met at a vertex: the optimum is a
/// single normal or the direction equidistant from 2 or 3 of them (KKT + Caratheodory), so
/// all O(n^3) such candidates (and the average normal) are scored in O(n) each; n is the
/// number of face uses at a vertex, rarely above 12. Throws Error(Internal) for an
/// empty set or a non-finite normal.
GrowthDirection growthDirection(std::span<const Vec3> faceNormals,
                                const GrowthDirectionOptions& options = {});

/// The thesis' direction (5.7): the normalised average of the normals, scored the same way
/// (for comparison; zero direction and visible = false if the normals cancel out).
GrowthDirection averageNormalDirection(std::span<const Vec3> faceNormals);

/// min_i direction . n_i (the score of a direction; +infinity for an empty set).
double minDotWith(const Vec3& direction, std::span<const Vec3> faceNormals);

}  // namespace galm::layers
