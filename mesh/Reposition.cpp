// Vertex repositioning (A.6): try the target, then bisect towards the current location, in
// real space inside a region and in parameter space on a model edge or face.
#include <cmath>
#include <limits>

#include "common/Check.h"
#include "mesh/Modify.h"
#include "mesh/ModifyDetail.h"

namespace galm::mesh {

namespace {

// True if every element around `vertex` stays valid with the vertex at x.
bool validAt(const Mesh& mesh, Entity vertex, const std::vector<Entity>& star, const Vec3& x,
             const ModifyOptions& options) {
  const detail::Positions now(mesh, Entity{}, Vec3::Zero());
  const detail::Positions after(mesh, vertex, x);
  for (Entity e : star) {
    if (e.topo != Topo::Tet && e.topo != Topo::Triangle) continue;
    const EntityList ev = mesh.vertices(e);
    const detail::Planned p = detail::planOf(e.topo, mesh.classification(e), ev);
    const Vec3 before = e.topo == Topo::Triangle
                            ? detail::normalOf(std::span(ev.begin(), ev.end()), now)
                            : Vec3::Zero();
    if (!detail::plannedValid(p, after, before, options)) return false;
  }
  return true;
}

// The parameter midway between `from` and `to`. Where the entity is periodic, the midpoint
// may land across the parametric jump, diametrically opposite to the wanted one: the
// candidates shifted by half a period are evaluated too and the one nearest the current
// location wins (A.6).
Vec2 midParam(const EntityGeometry& geometry, EntityId on, const Vec2& from, const Vec2& to,
              const Vec3& current, Vec3& point) {
  const Vec2 mid = 0.5 * (from + to);
  const Vec2 period = geometry.period(on);
  const int dims = on.dim == 1 ? 1 : 2;
  Vec2 bestParam = mid;
  double bestDist = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < 4; ++mask) {
    Vec2 candidate = mid;
    bool skip = false;
    for (int k = 0; k < 2; ++k) {
      if (!(mask & (1 << k))) continue;
      if (k >= dims || period[k] == 0.0) skip = true;
      candidate[k] += 0.5 * period[k];
    }
    if (skip) continue;
    const Vec3 x = geometry.point(on, candidate);
    const double dist = (x - current).squaredNorm();
    if (dist < bestDist) {
      bestDist = dist;
      bestParam = candidate;
      point = x;
    }
  }
  return bestParam;
}

}  // namespace

bool repositionVertex(Mesh& mesh, Entity vertex, const Vec3& target, const Vec2& targetParam,
                      const EntityGeometry* geometry, const ModifyOptions& options) {
  GALM_CHECK(vertex.topo == Topo::Vertex && mesh.alive(vertex),
             "repositionVertex needs a live vertex");
  const EntityId on = mesh.classification(vertex);
  if (on.dim == 0) return false;  // a vertex on a model vertex cannot move
  const bool parametric = on.dim == 1 || on.dim == 2;
  GALM_CHECK(!parametric || geometry != nullptr,
             "repositioning on a model edge or face needs its geometry");
  const std::vector<Entity> star = detail::upwardClosure(mesh, vertex);
  const Vec3 current = mesh.point(vertex);
  const Vec2 currentParam = mesh.param(vertex);

  Vec3 x = target;
  Vec2 u = targetParam;
  for (int attempt = 0; attempt <= options.maxBisections; ++attempt) {
    if (attempt > 0) {
      if (parametric) {
        u = midParam(*geometry, on, currentParam, u, current, x);
      } else {
        x = 0.5 * (current + x);
      }
    }
    if (validAt(mesh, vertex, star, x, options)) {
      mesh.setPoint(vertex, x, parametric ? u : currentParam);
      return true;
    }
  }
  return false;
}

}  // namespace galm::mesh
