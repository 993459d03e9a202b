#pragma once
/// \file LayerProximity.h
/// The proximity rule applied before the layers are built: a growth curve's total
/// thickness never exceeds a fraction of the gap to the opposite wall along its direction,
/// and leaves the volume fill a gap of at least a fraction of the local mesh size (a gap
/// much thinner than the triangles around it can only be filled with folded tets). The
/// first layer height and the number of layers are kept where they fit; the upper layers
/// are thinned first (what CFD users ask for), and only then are layers dropped.

#include <vector>

#include "attrib/SpacingLaws.h"
#include "common/Vec.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthCurveRepair.h"
#include "mesh/Mesh.h"

namespace galm::layers {

/// Options of the proximity rule.
struct ProximityOptions {
  /// Largest share of the gap to the opposite wall one curve's layers may take (both
  /// walls may grow layers into the gap: 0.45 leaves a tenth of it); 0: off.
  double gapFraction = 0.45;
  /// Smallest gap left between the layer tops of two walls, as a share of the local
  /// surface mesh size; 0: none. In a gap narrower than that (a thin block against a
  /// wall, a slot under the mesh size) it is `minFillShare` of the gap instead.
  double minFillGap = 0.25;
  /// Share of the gap the fill keeps where minFillGap would take it all: the fill there is
  /// thinner than the mesh size whatever the layers do, and dropping every layer would
  /// thin them silently where analysts need them (narrow gaps).
  double minFillShare = 1.0 / 3.0;
  /// Largest share of the height at which a curve meets a converging neighbour (in a
  /// concave corner or pocket) its layers may reach; 0: off.
  double convergenceFraction = 0.5;
};

/// A ray from a growth curve's base vertex along its direction.
struct WallRay {
  mesh::Entity base;  ///< the base vertex (its own triangles are not hits)
  Vec3 origin;        ///< its point
  Vec3 direction;     ///< unit direction
  double offset = 0;  ///< the ray starts this far along the direction (off the wall)
};

/// Distance along each ray to the first triangle of `mesh` classified on a model face
/// (+infinity if none is hit), with a bounding-volume tree of the triangles (CGAL's AABB
/// tree: ray queries, which the box intersection of the collision check does not answer).
/// The base vertex's triangles and triangles in the ray's plane are not hits.
std::vector<double> distancesToWalls(const mesh::Mesh& mesh, const std::vector<WallRay>& rays);

/// The largest total thickness the rule allows for a curve with a gap `gap` to the
/// opposite wall and local surface mesh size `meshSize`.
double proximityLimit(double gap, double meshSize, const ProximityOptions& options);

/// Applies the rule to every growth curve with layers (`direction`: its unit growth
/// direction), re-placing the nodes of those it thins; returns how many it thinned.
int limitByProximity(const mesh::Mesh& mesh, std::vector<GrowthCurve>& curves,
                     const std::vector<Vec3>& direction, const ProximityOptions& options);

/// The height at which straight curves from a and b along unit directions da and db
/// meet: where their distance along the line from a to b falls to zero (+infinity if they
/// do not converge, or share their base point).
double convergenceHeight(const Vec3& a, const Vec3& da, const Vec3& b, const Vec3& db);

/// Limits every curve with layers to `options.convergenceFraction` of the smallest
/// convergence height with the curves adjacent to it in `topo` (`direction`: unit growth
/// directions), thinning from the top like the proximity rule. The shrinking of 6.4 would
/// find the same curves invalid one by one; limited here, in one pass over the edges,
/// they keep their first height. Returns how many curves it thinned.
int limitByConvergence(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
                       const std::vector<Vec3>& direction, const ProximityOptions& options);

}  // namespace galm::layers
