#pragma once
/// \file RetriangulatedSurface.h
/// The self-intersection check of the surface that the model face retriangulation (7.6,
/// FaceRetriangulation.h) would make: each face's plan is built in its own tangent plane,
/// so a new triangle can still cross the mesh of another face (a second face without
/// layers close across the junction, the other side of a thin wall) or the new triangles
/// of another plan. The thesis repairs such a crossing by splits of unconstrained entities;
/// galm refuses the face instead, and the caller peels it (its layers end there), so that
/// what reaches the volume mesher never crosses itself.

#include <vector>

#include "common/Vec.h"
#include "layers/FaceRetriangulation.h"
#include "layers/GrowthCurve.h"
#include "mesh/Mesh.h"

namespace galm::layers {

/// A new triangle of a plan that crosses another triangle of the surface.
struct SurfaceCrossing {
  int face = -1;       ///< the model face of the plan whose new triangle crosses
  int otherFace = -1;  ///< the model face of the triangle it crosses
  Vec3 near = Vec3::Zero();  ///< the centroid of the new triangle
};

/// The crossings between the plans' new triangles (fill and footprint) and every triangle
/// of the surface after the plans (the mesh's face triangles the plans keep, and the new
/// ones), other than in shared vertices and the edges between them (exact predicates,
/// CGAL's box intersection: O(N log N) in the surface's triangles). `curves` gives the
/// positions of the curve nodes the new triangles use. At most `maxCrossings` are found.
std::vector<SurfaceCrossing> findSurfaceCrossings(const mesh::Mesh& mesh,
                                                  const std::vector<GrowthCurve>& curves,
                                                  const RetriangulationPlans& plans,
                                                  int maxCrossings = 100);

}  // namespace galm::layers
