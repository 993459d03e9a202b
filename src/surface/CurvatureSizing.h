#pragma once
/// \file CurvatureSizing.h
/// Curvature-based target sizes, one per model face and edge: the edge length that puts
/// `elementsPerCircle` edges on a full turn of the entity's (robust) largest curvature.
/// Sizes are computed once from samples of the CAD geometry rather than by Gmsh at mesh
/// vertices: Gmsh's per-vertex curvature blows up near singular points (cone apices,
/// poles) and spreads tiny sizes over whole faces.

#include <vector>

#include "model/Model.h"

namespace galm::surface {

/// Largest curvature over a grid of samples inside the trimmed face, ignoring the top 10%
/// of the samples (isolated singular points). 0 for a plane.
double robustFaceCurvature(const model::Model& model, int face);

/// Largest curvature of an edge over samples along it (finite differences of the tangent).
double edgeCurvature(const model::Model& model, int edge);

/// Target size of every face (index = face tag) and edge (second vector) from curvature:
/// 2*pi / (elementsPerCircle * curvature), clamped to [minSize, maxSize]; maxSize where the
/// entity is flat or straight.
struct CurvatureSizes {
  std::vector<double> faces;  ///< by model face tag
  std::vector<double> edges;  ///< by model edge tag
};

/// Computes the sizes; elementsPerCircle <= 0 gives maxSize everywhere.
CurvatureSizes computeCurvatureSizes(const model::Model& model, int elementsPerCircle,
                                     double minSize, double maxSize);

}  // namespace galm::surface
