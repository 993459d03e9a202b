// The change: a thin body's tets and side strips replaced by the plan's, the neighbours'
// tets on shared side strips made again.

#include "thin/BodyRemesher.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

int BodyRemesher::commit(int region) {
  // The neighbours' tets on re-made side strips go first (they are filled again last).
  std::optional<NeighbourCavity> hole;
  if (!refill_.empty()) hole = openNeighbours(mesh_, closure_, refill_, region);
  // Delete the region's tets and everything not on the reference walls' closure.
  for (Entity t : mesh_.entities(3))
    if (mesh_.classification(t) == EntityId{3, region}) mesh_.destroy(t);
  auto keep = [&](Entity e) {
    EntityId on = mesh_.classification(e);
    return on.dim < 3 && onRef(on) && !(on.dim == 2 && !walls_.ref.count(on.tag));
  };
  for (int d = 2; d >= 0; --d)
    for (Entity e : mesh_.entities(d)) {
      if (keep(e) || !mesh_.up(e).empty()) continue;
      EntityId on = mesh_.classification(e);
      bool mine = on == EntityId{3, region} || (on.dim == 2 && walls_.faces.count(on.tag)) ||
                  (on.dim < 2 && !closure_.facesAt(on).empty() &&
                   std::all_of(closure_.facesAt(on).begin(), closure_.facesAt(on).end(),
                               [&](int f) { return walls_.faces.count(f) > 0; }));
      if (mine) mesh_.destroy(e);
    }
  // New vertices.
  std::map<Entity, std::vector<Entity>> chain;  // reference vertex -> levels 0..n
  for (auto& [v, p] : paths_) {
    std::vector<Entity> c{v};
    const auto reused = reused_.find(v);  // (a seam's image is the vertex that is there)
    for (size_t k = 0; k < p.points.size(); ++k) {
      const Located& l = p.points[k];
      c.push_back(!p.existing.empty() ? p.existing[k]
                  : k + 1 == p.points.size() && reused != reused_.end()
                      ? reused->second
                      : mesh_.createVertex(l.point, l.on, l.param));
    }
    chain[v] = std::move(c);
  }
  // Path edges on their entity.
  for (auto& [v, c] : chain) {
    EntityId on = paths_[v].on;
    for (int k = 0; k < n_; ++k) {
      Entity e[2] = {c[k], c[k + 1]};
      if (!mesh_.findEdge(c[k], c[k + 1]).valid()) mesh_.buildEntity(Topo::Edge, on, e);
    }
  }
  // Image edges of reference edges: on the opposite model edge or face.
  for (Entity e : mesh_.entities(1)) {
    EntityId on = mesh_.classification(e);
    if (on.dim > 2 || !onRef(on) || (on.dim == 2 && !walls_.ref.count(on.tag))) continue;
    Entity a = mesh_.down(e, 0), b = mesh_.down(e, 1);
    if (!chain.count(a) || !chain.count(b)) continue;
    Entity ia = chain[a].back(), ib = chain[b].back();
    if (mesh_.findEdge(ia, ib).valid()) continue;
    Entity ends[2] = {ia, ib};
    mesh_.buildEntity(Topo::Edge, imageEdgeOn_.at(e), ends);
  }
  for (const BodyColumn& c : columns_) {
    auto at = [&](int corner, int level) { return chain[c.base[corner]][level]; };
    Entity top[3] = {at(0, n_), at(1, n_), at(2, n_)};
    if (!mesh_.findEntity(Topo::Triangle, top).valid()) mesh_.buildEntity(Topo::Triangle, c.top, top);
    // Side strips on the side faces.
    for (int s = 0; s < 3; ++s) {
      Entity ref = mesh_.findEdge(c.base[s], c.base[(s + 1) % 3]);
      std::set<int> sides = sideFacesAt(mesh_.classification(ref));
      if (mesh_.classification(ref).dim != 1 || sides.size() != 1) continue;
      int side = *sides.begin();
      int x = s, y = (s + 1) % 3, i = 0, j = 0;
      SideOrder order = zigzagSide(std::vector<bool>(n_, c.base[y] < c.base[x]));
      for (uint8_t step : order) {
        Entity tri[3] = {at(x, i), at(y, j), step == 0 ? at(x, i + 1) : at(y, j + 1)};
        (step == 0 ? i : j)++;
        if (!mesh_.findEntity(Topo::Triangle, tri).valid())
          mesh_.buildEntity(Topo::Triangle, {2, side}, tri);
      }
    }
    for (const auto& t : c.tets) {
      Entity v[4];
      for (int i = 0; i < 4; ++i) v[i] = at(t[i][0], t[i][1]);
      mesh_.buildEntity(Topo::Tet, {3, region}, v);
    }
  }
  if (!hole) return 0;
  const int before = mesh_.count(Topo::Tet);
  refillNeighbours(mesh_, *hole, region, scaleInvariant_);
  return mesh_.count(Topo::Tet) - before;
}
}  // namespace galm::thin
