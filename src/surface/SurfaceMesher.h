#pragma once
/// \file SurfaceMesher.h
/// The surface mesh: Gmsh meshes the *same* OCCT shape the model layer built (imported by
/// pointer), so that every Gmsh entity is one model entity. The result is a mesh::Mesh of
/// vertices, edges and triangles classified on model vertices, edges and faces, with
/// parametric coordinates, and every triangle oriented along its model face's +1 normal.

#include <functional>
#include <map>
#include <vector>

#include "common/Log.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "surface/SurfaceFolds.h"

namespace galm::surface {

/// Options of the surface mesher. Sizes are in model units.
struct SurfaceOptions {
  double size = 0.0;             ///< global target edge length; 0: bounding-box diagonal / 40
  /// Gmsh meshes the model's canonical copy, scaled and rounded (model/Canonical.h),
  /// so that the mesh is the same up to the scale whatever unit the part is drawn in
  /// (README, *Units*). On by default; off, Gmsh meshes the model at its own scale.
  bool scaleInvariant = true;
  double minSize = 0.0;          ///< smallest edge length curvature sizing may ask for; 0: size / 20
  /// Curvature sizing: edges per 2*pi of curvature (0: off). 32 keeps the volume lost by
  /// chords on a circular section under 0.7% (1 - sin(t)/t with t = 2*pi/32).
  int elementsPerCircle = 32;
  std::map<int, double> faceSizes;  ///< per model face tag: target edge length there
  /// Per model edge tag: target edge length there; overrides the sizes of the faces around
  /// the edge (which otherwise give it their smallest size).
  std::map<int, double> edgeSizes;
  /// Spatially varying size of a model face at a point (attribute-file expressions); <= 0:
  /// nothing asked there. Used for faces not in faceSizes (which wins, so the volume-accuracy
  /// refinement can still halve a face). Empty: none.
  std::function<double(int face, const Vec3& p)> faceSizeAt;
  /// Spatially varying size of a model edge at a point; <= 0: nothing asked. Used for edges
  /// not in edgeSizes. Empty: none.
  std::function<double(int edge, const Vec3& p)> edgeSizeAt;
  /// A cap on every size at a point, whatever asked for it (the volume fill's refinement
  /// beside the layers, layers/FillSizing.h); +infinity or <= 0: none there. Empty: none.
  std::function<double(const Vec3& p)> capAt;
  /// A cap on the size of one model face at a point, and on its edges and vertices there
  /// (the end sections of thin walls, driver/ThinWallLayers.h); +infinity or <= 0: none
  /// there. Empty: none.
  std::function<double(int face, const Vec3& p)> faceCapAt;
  int algorithm = 6;             ///< Gmsh 2D algorithm (6: Frontal-Delaunay, 5: Delaunay, 1: MeshAdapt)
  /// The repair of folded triangles (SurfaceFolds.h); a face it leaves folded is meshed
  /// again with MeshAdapt.
  FoldOptions folds;
};

/// Gmsh entity tag <-> model tag, per dimension (Gmsh tags are 1-based and need not follow
/// the model's numbering; the map is established by geometry and checked to be one-to-one).
struct TagMap {
  std::array<std::vector<int>, 4> modelOfGmsh;  ///< [dim][gmshTag] -> model tag (-1: none)
  std::array<std::vector<int>, 4> gmshOfModel;  ///< [dim][modelTag] -> Gmsh tag
};

/// Imports the model's shape into the current Gmsh session and maps Gmsh tags to model
/// tags. Requires a live GmshSession. Throws Error(Meshing) if the entities do not map one
/// to one.
TagMap importModel(const model::Model& model);

/// Meshes the surfaces of `model` with Gmsh and returns the classified surface mesh.
/// Throws Error(Meshing) naming the model face if a face gets no triangles.
mesh::Mesh meshSurface(const model::Model& model, const SurfaceOptions& options,
                       const Logger& log = Logger());

}  // namespace galm::surface
