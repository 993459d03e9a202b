#include "mesh/ModifyDetail.h"

#include <algorithm>
#include <cmath>

#include "common/Predicates.h"
#include "mesh/Quality.h"

namespace galm::mesh::detail {

Planned planOf(Topo topo, EntityId on, const EntityList& list) {
  Planned p;
  p.topo = topo;
  p.on = on;
  p.count = list.size();
  for (int i = 0; i < list.size(); ++i) p.verts[i] = list[i];
  return p;
}

bool isSimplex(Topo t) {
  return t == Topo::Vertex || t == Topo::Edge || t == Topo::Triangle || t == Topo::Tet;
}

bool positiveTet(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return orient3d(a, b, c, d) > 0.0;
}

Vec3 normalOf(std::span<const Entity> verts, const Positions& pos) {
  return triangleNormal(pos(verts[0]), pos(verts[1]), pos(verts[2]));
}

bool turnAcceptable(const Vec3& before, const Vec3& after, double maxDegrees) {
  if (after.squaredNorm() == 0.0 || before.squaredNorm() == 0.0) return false;
  const double cosine = std::clamp(before.normalized().dot(after.normalized()), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI <= maxDegrees;
}

std::vector<Entity> upwardClosure(const Mesh& mesh, Entity e) {
  std::vector<Entity> out;
  for (int d = e.dim() + 1; d <= 3; ++d) {
    std::vector<Entity> level = mesh.computeAdjacent(e, d);
    out.insert(out.end(), level.begin(), level.end());
  }
  return out;
}

bool plannedValid(const Planned& planned, const Positions& pos, const Vec3& before,
                  const ModifyOptions& options) {
  if (planned.topo == Topo::Tet) {
    const auto& v = planned.verts;
    return positiveTet(pos(v[0]), pos(v[1]), pos(v[2]), pos(v[3]));
  }
  if (planned.topo == Topo::Triangle && planned.on.dim == 2)
    return turnAcceptable(before, normalOf(planned.vertices(), pos), options.maxNormalTurnDegrees);
  return true;
}

void replaceCavity(Mesh& mesh, std::vector<Entity> doomed, std::vector<Planned> plans,
                   Entity newVertex) {
  std::sort(doomed.begin(), doomed.end(),
            [](Entity a, Entity b) { return a.dim() != b.dim() ? a.dim() > b.dim() : a < b; });
  doomed.erase(std::unique(doomed.begin(), doomed.end()), doomed.end());
  for (Entity e : doomed) mesh.destroy(e);
  // Stable: within a dimension the plans keep the caller's order, so that results (and the
  // LIFO reuse of the slots just freed) are deterministic.
  std::stable_sort(plans.begin(), plans.end(), [](const Planned& a, const Planned& b) {
    return dimOf(a.topo) < dimOf(b.topo);
  });
  for (Planned& p : plans) {
    for (int i = 0; i < p.count; ++i)
      if (p.verts[i] == kNewVertex) p.verts[i] = newVertex;
    if (!mesh.findEntity(p.topo, p.vertices()).valid() || dimOf(p.topo) == 3)
      mesh.buildEntity(p.topo, p.on, p.vertices());
  }
}

}  // namespace galm::mesh::detail
