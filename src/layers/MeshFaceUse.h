#pragma once
/// \file MeshFaceUse.h
/// The boundary-layer method's basic abstractions over the surface mesh (thesis 5.1): mesh
/// face uses, mesh manifolds (Def. 3.11) and face-use subsets sharing a growth curve (5.5).

#include <compare>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::layers {

/// A mesh face use: a triangle classified on a model face, and the side it is used from.
/// side +1 is the side its right-hand normal points to (galm orients boundary triangles
/// along their model face's +1 normal, so this is the model face use {face, +1}).
struct MeshFaceUse {
  mesh::Entity face;  ///< the triangle
  int side = +1;      ///< +1 or -1
  auto operator<=>(const MeshFaceUse&) const = default;
};

/// Unit normal of a mesh face use: side times the triangle's right-hand normal (zero for a
/// degenerate triangle).
Vec3 normalOf(const mesh::Mesh& mesh, MeshFaceUse use);

/// A mesh manifold at a vertex (Def. 3.11): face uses around the vertex connected through
/// edge uses, listed in the order they are traversed (5.4).
struct MeshManifold {
  mesh::Entity vertex;             ///< the mesh vertex
  std::vector<MeshFaceUse> uses;   ///< in traversal order around the vertex
  bool closed = true;              ///< false if the traversal ended at an open boundary
};

/// A subset of a manifold's face uses that share one growth curve (5.5).
struct FaceUseSubset {
  mesh::Entity vertex;             ///< the mesh vertex
  int manifold = 0;                ///< index of the manifold it came from
  std::vector<MeshFaceUse> uses;   ///< consecutive uses of that manifold
};

}  // namespace galm::layers
