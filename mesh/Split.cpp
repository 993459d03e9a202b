// Edge, face and region split (A.1-A.3) as one operation: every entity that contains the
// split simplex is replaced by copies in which one of the simplex's vertices is swapped for
// the new vertex. Swapping a vertex in place keeps each copy's orientation, so boundary
// triangles and tets keep the orientation of the entity they split.
#include <string>

#include "common/Check.h"
#include "mesh/Modify.h"
#include "mesh/ModifyDetail.h"

namespace galm::mesh {

namespace {

using detail::kNewVertex;
using detail::Planned;

std::optional<Entity> splitSimplex(Mesh& mesh, Entity target, const Vec3& x, const Vec2& param,
                                   const ModifyOptions& options) {
  GALM_CHECK(mesh.alive(target), std::string("split of a dead ") + nameOf(target.topo));
  std::vector<Entity> cavity = detail::upwardClosure(mesh, target);
  cavity.insert(cavity.begin(), target);
  for (Entity e : cavity)
    if (!detail::isSimplex(e.topo)) return std::nullopt;

  const EntityList splitVerts = mesh.vertices(target);
  const detail::Positions now(mesh, Entity{}, Vec3::Zero());
  const detail::Positions after(mesh, kNewVertex, x);
  std::vector<Planned> plans;
  for (Entity e : cavity) {
    const EntityList verts = mesh.vertices(e);
    const Vec3 before = e.topo == Topo::Triangle
                            ? detail::normalOf(std::span(verts.begin(), verts.end()), now)
                            : Vec3::Zero();
    for (Entity s : splitVerts) {
      Planned p = detail::planOf(e.topo, mesh.classification(e), verts);
      for (int i = 0; i < p.count; ++i)
        if (p.verts[i] == s) p.verts[i] = kNewVertex;
      if (!detail::plannedValid(p, after, before, options)) return std::nullopt;
      plans.push_back(p);
    }
  }
  const EntityId on = mesh.classification(target);
  // All checks passed: only now does the mesh change.
  Entity v = mesh.createVertex(x, on, param);
  detail::replaceCavity(mesh, cavity, std::move(plans), v);
  return v;
}

}  // namespace

std::optional<Entity> splitEdge(Mesh& mesh, Entity edge, const Vec3& x, const Vec2& param,
                                const ModifyOptions& options) {
  GALM_CHECK(edge.topo == Topo::Edge, "splitEdge needs an edge");
  return splitSimplex(mesh, edge, x, param, options);
}

std::optional<Entity> splitFace(Mesh& mesh, Entity face, const Vec3& x, const Vec2& param,
                                const ModifyOptions& options) {
  GALM_CHECK(face.topo == Topo::Triangle, "splitFace needs a triangle");
  return splitSimplex(mesh, face, x, param, options);
}

std::optional<Entity> splitRegion(Mesh& mesh, Entity region, const Vec3& x,
                                  const ModifyOptions& options) {
  GALM_CHECK(region.topo == Topo::Tet, "splitRegion needs a tet");
  return splitSimplex(mesh, region, x, Vec2::Zero(), options);
}

}  // namespace galm::mesh
