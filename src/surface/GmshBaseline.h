#pragma once
/// \file GmshBaseline.h
/// Gmsh's own tetrahedral mesher on the same model, as the baseline that benchmarks report
/// galm's figures against (measured in the same run: these machines are noisy).

#include "model/Model.h"

namespace galm::surface {

/// What Gmsh's mesher produced and how long it took.
struct BaselineResult {
  double surfaceSeconds = 0;  ///< Gmsh generate(2)
  double volumeSeconds = 0;   ///< Gmsh generate(3) after it (Delaunay, default options)
  size_t triangles = 0;       ///< surface triangles
  size_t tets = 0;            ///< tetrahedra
};

/// Meshes the model with Gmsh alone at a uniform size (no curvature sizing), surfaces then
/// volume. Throws Error(Meshing) if Gmsh fails.
BaselineResult meshWithGmshAlone(const model::Model& model, double size);

}  // namespace galm::surface
