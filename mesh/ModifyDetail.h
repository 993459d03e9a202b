#pragma once
/// \file ModifyDetail.h
/// Private helpers shared by the local modifications (not part of the mesh API): planned
/// entities, geometric validity through orient3d and normal turns, and the "delete the
/// cavity, build the new entities" step every operation ends with.

#include <vector>

#include "mesh/Mesh.h"
#include "mesh/Modify.h"

namespace galm::mesh::detail {

/// Placeholder handle for a vertex that an operation will create once its checks pass.
inline constexpr Entity kNewVertex{Topo::Vertex, -2};

/// An entity an operation will build: topology, classification and canonical vertices.
struct Planned {
  Topo topo = Topo::Edge;        ///< shape
  EntityId on;                   ///< classification
  std::array<Entity, 8> verts{};  ///< vertices in canonical order (may hold kNewVertex)
  int count = 0;                 ///< number of vertices
  /// The vertices as a span.
  std::span<const Entity> vertices() const { return {verts.data(), size_t(count)}; }
};

/// A plan entry with the vertices of `list` (canonical order) and classification `on`.
Planned planOf(Topo topo, EntityId on, const EntityList& list);

/// Vertex positions of a mesh with one vertex (possibly kNewVertex) at a trial location.
class Positions {
 public:
  /// Positions of `mesh`, except `moved` which is taken at `at`.
  Positions(const Mesh& mesh, Entity moved, const Vec3& at) : mesh_(mesh), moved_(moved), at_(at) {}
  /// Position of vertex v.
  const Vec3& operator()(Entity v) const { return v == moved_ ? at_ : mesh_.point(v); }

 private:
  const Mesh& mesh_;
  Entity moved_;
  Vec3 at_;
};

/// True for the simplicial topologies the modifications handle (edges, triangles, tets).
bool isSimplex(Topo t);

/// True if tet (a, b, c, d) has positive volume (exact predicate).
bool positiveTet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Right-hand unit normal of triangle `verts` at positions `pos` (zero if degenerate).
Vec3 normalOf(std::span<const Entity> verts, const Positions& pos);

/// True if `after` is a non-degenerate normal within maxDegrees of `before` (A.7, crit. 3).
bool turnAcceptable(const Vec3& before, const Vec3& after, double maxDegrees);

/// All entities of higher dimension than e that contain it, ordered by dimension then handle.
std::vector<Entity> upwardClosure(const Mesh& mesh, Entity e);

/// True if `planned` is geometrically valid: a tet positive, a triangle classified on a model
/// face not turned from `before` (its normal before the change) beyond the options' limit.
bool plannedValid(const Planned& planned, const Positions& pos, const Vec3& before,
                  const ModifyOptions& options);

/// Destroys `doomed` (any order: it is sorted top-down) and builds `plans` bottom-up, with
/// kNewVertex replaced by `newVertex`. Sub-entities not in a plan are found or created by
/// buildEntity with the classification of the entity being built.
void replaceCavity(Mesh& mesh, std::vector<Entity> doomed, std::vector<Planned> plans,
                   Entity newVertex = Entity{});

}  // namespace galm::mesh::detail
