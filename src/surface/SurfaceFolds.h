#pragma once
/// \file SurfaceFolds.h
/// Folded triangles in a surface mesh, and their repair by edge swaps (A.4) inside the
/// model face. Gmsh's Delaunay mesher and Frontal-Delaunay mesh a face in its parameter
/// plane; at a point where the parametrisation degenerates (the pole of a sphere, the apex
/// of a cone) the fan of triangles around it can fold: one triangle runs the wrong way round
/// the pole and covers its neighbours' wedge backwards, so the surface overlaps itself
/// there. Gmsh's own remedy (Mesh.AlgorithmSwitchOnFailure) meshes the whole face again with
/// MeshAdapt, which on a face of 10^5-10^6 triangles runs for hours; galm turns that switch
/// off, finds the folds itself and unfolds them locally.

#include <functional>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::surface {

/// The unit +1 normal of model face `face` at mesh vertex `v` (on the face or on its
/// boundary), or zero where it gives none (a model vertex, a degenerate point).
using FaceNormalAt = std::function<Vec3(int face, mesh::Entity v)>;

/// Options of the fold repair.
struct FoldOptions {
  int passes = 4;  ///< sweeps of edge swaps over the folded triangles left
};

/// What the fold repair found and did.
struct FoldStats {
  int folded = 0;              ///< folded triangles before the repair
  int swaps = 0;               ///< edge swaps made
  int left = 0;                ///< folded triangles after the repair
  std::vector<int> facesLeft;  ///< model faces with folded triangles left, ascending
};

/// True if surface triangle `t` (classified on a model face) is folded: its right-hand
/// normal points against the sum of the face's normals at its three vertices (Gmsh's own
/// validity test of a face mesh). A triangle whose vertices give no normal is not judged.
bool isFolded(const mesh::Mesh& mesh, mesh::Entity t, const FaceNormalAt& normal);

/// The folded triangles among the mesh's triangles on model faces, in index order.
std::vector<mesh::Entity> foldedTriangles(const mesh::Mesh& mesh, const FaceNormalAt& normal);

/// Unfolds the folded triangles by swapping one of their edges inside the model face: a swap
/// is made only if both new triangles are unfolded (so each swap lowers the count). Keeps
/// every triangle's classification and the face's orientation. Deterministic.
FoldStats unfoldTriangles(mesh::Mesh& mesh, const FaceNormalAt& normal, const FoldOptions& options = {});

}  // namespace galm::surface
