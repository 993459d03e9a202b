#include "volume/SliverRemoval.h"

#include <algorithm>

#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::volume {

namespace {

double minDihedral(const mesh::Mesh& m, mesh::Entity tet) {
  auto v = m.vertices(tet);
  double a[6];
  mesh::tetDihedralAngles(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]), a);
  return *std::min_element(a, a + 6);
}

std::vector<mesh::Entity> sliversOf(const mesh::Mesh& m, const SliverOptions& o) {
  std::vector<mesh::Entity> out;
  for (mesh::Entity t : m.entities(3))
    if (t.topo == mesh::Topo::Tet && !(o.isFixed && o.isFixed(t)) &&
        minDihedral(m, t) < o.maxDihedralToFixDeg)
      out.push_back(t);
  return out;
}

// True if a swap of edge e would remove a fixed tet (every tet around e is removed).
bool touchesFixed(const mesh::Mesh& m, mesh::Entity e, const SliverOptions& o) {
  if (!o.isFixed) return false;
  for (mesh::Entity f : m.up(e))
    for (mesh::Entity r : m.up(f))
      if (o.isFixed(r)) return true;
  return false;
}

}  // namespace

SliverStats removeSlivers(mesh::Mesh& m, const SliverOptions& options) {
  SliverStats stats;
  if (options.maxDihedralToFixDeg <= 0) return stats;
  std::vector<mesh::Entity> slivers = sliversOf(m, options);
  stats.slivers = int(slivers.size());
  mesh::ModifyOptions modify;
  modify.swapRequiresImprovement = true;
  for (int pass = 0; pass < options.passes && !slivers.empty(); ++pass) {
    int swapped = 0;
    for (mesh::Entity t : slivers) {
      // An earlier swap may have deleted this tet (or reused its slot for a good one).
      if (!m.alive(t) || minDihedral(m, t) >= options.maxDihedralToFixDeg) continue;
      mesh::EntityList edges;
      for (mesh::Entity f : m.downs(t))
        for (mesh::Entity e : m.downs(f)) {
          if (std::find(edges.begin(), edges.end(), e) == edges.end()) edges.push(e);
        }
      for (mesh::Entity e : edges) {
        if (!m.alive(e) || m.classification(e).dim != 3) continue;  // keep the boundary
        if (touchesFixed(m, e, options)) continue;
        if (mesh::swapEdge(m, e, modify)) {
          ++swapped;
          break;  // t is gone
        }
      }
    }
    stats.swaps += swapped;
    slivers = sliversOf(m, options);
    if (swapped == 0) break;
  }
  stats.left = int(slivers.size());
  return stats;
}

}  // namespace galm::volume
