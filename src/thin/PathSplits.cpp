#include "thin/PathSplits.h"

#include <algorithm>
#include <map>
#include <set>

#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Topo;

std::vector<Entity> shortPath(const mesh::Mesh& mesh, Entity from, Entity to, int limit) {
  std::map<Entity, Entity> parent{{from, Entity{}}};
  std::vector<Entity> frontier{from};
  for (int depth = 0; depth + 1 < limit && !frontier.empty() && !parent.count(to); ++depth) {
    std::vector<Entity> next;
    for (Entity v : frontier)
      for (Entity e : mesh.up(v)) {
        const Entity w = otherVertex(mesh, e, v);
        if (parent.emplace(w, v).second) next.push_back(w);
      }
    frontier = std::move(next);
  }
  if (!parent.count(to)) return {};
  std::vector<Entity> path;
  for (Entity v = to; v.valid(); v = parent.at(v)) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

namespace {

// True if splitting `edge` at its midpoint makes no tet over the bound and touches no fixed tet.
bool splitAllowed(const mesh::Mesh& mesh, Entity edge, const PathSplitOptions& o) {
  const Entity a = mesh.down(edge, 0), b = mesh.down(edge, 1);
  const Vec3 pa = mesh.point(a), pb = mesh.point(b), m = 0.5 * (pa + pb);
  double before = 0, after = 0;
  for (Entity t : mesh.computeAdjacent(edge, 3)) {
    if (o.isFixed && o.isFixed(t)) return false;
    std::vector<Vec3> others;
    for (Entity v : mesh.vertices(t))
      if (v != a && v != b) others.push_back(mesh.point(v));
    if (others.size() != 2) return false;
    before = std::max(before, mesh::tetMaxDihedralAngle(pa, pb, others[0], others[1]));
    after = std::max({after, mesh::tetMaxDihedralAngle(pa, m, others[0], others[1]),
                      mesh::tetMaxDihedralAngle(m, pb, others[0], others[1])});
  }
  return after <= std::max(o.maxDihedralDeg, before);
}

}  // namespace

PathSplitStats splitDeficientPaths(mesh::Mesh& mesh, const model::Model& model,
                                   const OppositeOptions& so, const PathSplitOptions& o) {
  PathSplitStats stats;
  for (int round = 0; round < o.rounds; ++round) {
    const OppositeSearch search = findOppositeVertices(mesh, model, so);
    stats.left = search.deficient;
    if (search.deficient == 0) break;
    // The longest interior edge of every deficient path's shortest path (by vertex pair,
    // in index order, so that the result does not depend on the order of the entries).
    std::set<std::pair<int, int>> chosen;
    for (const OppositeVertex& ov : search.vertices) {
      if (!ov.deficient(so.through) || (o.include && !o.include(ov.vertex))) continue;
      const std::vector<Entity> path = shortPath(mesh, ov.vertex, ov.opposite, so.through);
      Entity best;
      double longest = 0;
      for (size_t i = 0; i + 1 < path.size(); ++i) {
        const Entity e = mesh.findEdge(path[i], path[i + 1]);
        if (!e.valid() || mesh.classification(e).dim != 3) continue;
        const double l = (mesh.point(path[i + 1]) - mesh.point(path[i])).norm();
        if (l > longest) best = e, longest = l;
      }
      if (best.valid()) {
        const int u = mesh.down(best, 0).index, w = mesh.down(best, 1).index;
        chosen.insert({std::min(u, w), std::max(u, w)});
      }
    }
    ++stats.rounds;
    int made = 0;
    stats.refused = 0;
    for (const auto& [u, w] : chosen) {
      const Entity e = mesh.findEdge(Entity{Topo::Vertex, u}, Entity{Topo::Vertex, w});
      if (!e.valid()) continue;
      if (!splitAllowed(mesh, e, o)) {
        ++stats.refused;
        continue;
      }
      const Vec3 m = 0.5 * (mesh.point(mesh.down(e, 0)) + mesh.point(mesh.down(e, 1)));
      if (mesh::splitEdge(mesh, e, m, Vec2::Zero())) ++made;
    }
    stats.splits += made;
    if (made == 0) break;
  }
  if (stats.rounds == o.rounds) stats.left = findOppositeVertices(mesh, model, so).deficient;
  return stats;
}

}  // namespace galm::thin
