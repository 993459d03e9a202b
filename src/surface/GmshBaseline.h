#pragma once
/// \file GmshBaseline.h
/// Gmsh's own tetrahedral mesher on the same model, as the baseline that benchmarks report
/// galm's figures against (measured in the same run: these machines are noisy).

#include <set>
#include <vector>

#include "mesh/Mesh.h"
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

/// What Gmsh's own boundary layer (geo::extrudeBoundaryLayer) and volume fill produced on a
/// given surface mesh, and how long they took.
struct LayerBaselineResult {
  double transferSeconds = 0;   ///< handing the surface mesh to Gmsh as discrete surfaces
  double extrusionSeconds = 0;  ///< extrudeBoundaryLayer + meshing the layer volume alone
  double fillSeconds = 0;       ///< generate(3) of the volume between layer top and the rest
  size_t wallTriangles = 0;     ///< triangles extruded
  size_t layerElements = 0;     ///< 3D elements of the layer volume (tets unless recombined)
  size_t fillTets = 0;          ///< tets of the volume fill
  double tetVolume = 0;         ///< sum of |volume| of all tets (layers and fill)
};

/// Gmsh's own boundary layer on the same surface mesh: the triangles of `mesh` on the model
/// faces `wallFaces` become one discrete surface, oriented so that its normals point away
/// from the volume it encloses (so the wall must be closed: a body in a box), the others
/// another; extrudeBoundaryLayer grows one element per entry of `heights` (cumulative
/// heights of the layer tops above the wall, in model units) along Gmsh's averaged vertex
/// normals; then Gmsh's Delaunay mesher fills the volume between the layer top and the other
/// faces. Throws Error(Meshing) with Gmsh's message if Gmsh fails.
/// With `withFill` false, only the layers are made (fillSeconds and fillTets stay 0).
LayerBaselineResult layersWithGmsh(const mesh::Mesh& mesh, const std::set<int>& wallFaces,
                                   const std::vector<double>& heights, bool withFill = true);

}  // namespace galm::surface
