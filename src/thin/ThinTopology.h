#pragma once
/// \file ThinTopology.h
/// Small topology and geometry queries the thin-section method shares: closures of model
/// faces, the other vertex of an edge, outward normals of mesh faces at a vertex, and the
/// shortest edge path (Def. 11.1) by a meet-in-the-middle breadth-first search.

#include <optional>
#include <string>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::thin {

/// The model faces around each model entity, for closure tests (Def. 3.x: the closure of
/// a face holds the face, its edges and their vertices).
class ModelClosure {
 public:
  /// Precomputes the faces around every model edge and vertex of `model`.
  explicit ModelClosure(const model::Model& model);
  /// Model faces whose closure holds `e` (a face: itself; a region: none).
  const std::vector<int>& facesAt(EntityId e) const;
  /// True if `e` lies on the closure of model face `face`.
  bool onClosure(EntityId e, int face) const;

 private:
  std::vector<std::vector<int>> ofEdge_, ofVertex_, ofFace_;
  std::vector<int> none_;
};

/// The vertex of `edge` that is not `v`.
mesh::Entity otherVertex(const mesh::Mesh& mesh, mesh::Entity edge, mesh::Entity v);
/// The mesh vertices of model edge `edge` in order from `from` (a vertex at one of its
/// ends), along the mesh edges classified on it; at most `limit` vertices.
std::vector<mesh::Entity> chainAlongEdge(const mesh::Mesh& mesh, mesh::Entity from, EntityId edge,
                                         size_t limit);
/// The vertex of triangle `face` that is neither `a` nor `b`.
mesh::Entity thirdVertex(const mesh::Mesh& mesh, mesh::Entity face, mesh::Entity a,
                         mesh::Entity b);
/// Area-weighted unit normal, pointing out of the mesh, of the triangles classified on
/// model face `face` around vertex v (zero if there are none). With `region` (a face
/// between two regions), out of that region's tets.
Vec3 outwardNormal(const mesh::Mesh& mesh, mesh::Entity v, int face, int region = -1);
/// A parameter guess on model face `face` near vertex v (for fast closest-point queries):
/// v's own parameters if it is classified on the face, else those of a neighbour that is.
std::optional<Vec2> paramGuess(const mesh::Mesh& mesh, mesh::Entity v, int face);
/// Triangles around vertex v (any classification), sorted.
std::vector<mesh::Entity> facesAround(const mesh::Mesh& mesh, mesh::Entity v);
/// Tets around vertex v, sorted.
std::vector<mesh::Entity> tetsAround(const mesh::Mesh& mesh, mesh::Entity v);
/// The vertices of a shortest edge path from a to b along edges classified on `on` (a
/// region: its dimension-3 edges) with at most maxEdges edges; empty if there is none.
/// Deterministic: ties go to the smaller vertex index.
std::vector<mesh::Entity> shortestPath(const mesh::Mesh& mesh, mesh::Entity a, mesh::Entity b,
                                       EntityId on, int maxEdges);

/// A point as text for messages: "(x, y, z)".
std::string pointText(const Vec3& x);

}  // namespace galm::thin
