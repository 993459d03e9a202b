// Columns of the stacked-wedge refinement: which wall triangles start one, and their paths
// made straight (13.1.1) and N edges long (12.1).

#include "thin/ColumnRefiner.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "common/Check.h"
#include "common/Predicates.h"
#include "common/Thresholds.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "thin/CentroidSplit.h"
#include "thin/DiagonalDirections.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

void ColumnRefiner::findCandidates() {
  // (vertex, face) -> search entry. Faces between two regions are left to the thin
  // bodies: a column there would have to know its side.
  std::map<std::pair<int, int>, int> entry;
  for (size_t i = 0; i < search_.vertices.size(); ++i) {
    const OppositeVertex& ov = search_.vertices[i];
    if (ov.opposite.valid() && ov.region < 0) entry[{ov.vertex.index, ov.face}] = int(i);
  }
  std::set<std::array<Entity, 6>> seen;
  for (Entity f : mesh_.entities(2)) {
    EntityId on = mesh_.classification(f);
    if (on.dim != 2) continue;
    mesh::EntityList fv = mesh_.vertices(f);
    std::array<int, 3> ids{};
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      auto it = entry.find({fv[k].index, on.tag});
      ok = it != entry.end();
      if (ok) ids[k] = it->second;
    }
    if (!ok) continue;
    Entity opp[3];
    bool deficient = false, tooLong = false;
    for (int k = 0; k < 3; ++k) {
      const OppositeVertex& ov = search_.vertices[ids[k]];
      opp[k] = ov.opposite;
      deficient |= ov.deficient(n_);
      tooLong |= int(ov.path.size()) - 1 > n_;
    }
    if (!deficient || tooLong) continue;
    // The top is the opposite face; where two base vertices share an opposite vertex
    // (12.2.2, the triangle configuration) it is the edge between the two opposite
    // vertices; where all three do (the master tetrahedron), that one vertex.
    int distinct = 3 - (opp[0] == opp[1]) - (opp[1] == opp[2]) - (opp[0] == opp[2]);
    if (distinct == 0) distinct = 1;
    if (distinct == 3) {
      Entity top = mesh_.findEntity(Topo::Triangle, opp);
      if (!top.valid() || mesh_.classification(top).dim != 2) continue;
    } else if (distinct == 2) {
      Entity a = opp[0], b = opp[0] == opp[1] ? opp[2] : opp[1];
      if (!mesh_.findEdge(a, b).valid()) continue;
    }
    std::array<Entity, 6> key{fv[0], fv[1], fv[2], opp[0], opp[1], opp[2]};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) continue;
    ++result_.candidateColumns;
    std::array<int, 3> pid{};
    for (int k = 0; k < 3; ++k) pid[k] = pathFor(ids[k]);
    Column c;
    c.path = pid;
    c.sharedTops = 3 - distinct;
    columns_.push_back(c);
  }
}

int ColumnRefiner::pathFor(int entry) {
  auto it = pathOfEntry_.find(entry);
  if (it != pathOfEntry_.end()) return it->second;
  int id = paths_.add(search_.vertices[entry].path);
  pathOfEntry_[entry] = id;
  return id;
}

void ColumnRefiner::reposition() {
  ModelGeometry geometry(model_);
  std::map<Entity, int> uses;
  std::set<int> ids;
  for (const Column& c : columns_)
    if (!c.keep) ids.insert(c.path.begin(), c.path.end());
  for (int id : ids) ++uses[paths_[id].back()];
  for (int id : ids) {
    const Path& p = paths_[id];
    Entity v = p.front(), o = p.back();
    if (uses[o] > 1) continue;
    if (!moveTowards(o, mesh_.point(v), geometry)) moveTowards(v, mesh_.point(o), geometry);
    const Vec3 a = mesh_.point(v), b = mesh_.point(o);
    for (size_t k = 1; k + 1 < p.size(); ++k)
      if (mesh_.classification(p[k]).dim == 3)
        mesh::repositionVertex(mesh_, p[k], a + double(k) / double(p.size() - 1) * (b - a),
                               Vec2::Zero(), nullptr);
  }
}

bool ColumnRefiner::moveTowards(Entity x, const Vec3& to, const ModelGeometry& geometry) {
  EntityId on = mesh_.classification(x);
  if (on.dim == 0 || on.dim == 3) return false;
  model::ClosestPoint c = on.dim == 2 ? model_.closestPointOnFace(on.tag, to, mesh_.param(x))
                                      : model_.closestPointOnEdge(on.tag, to);
  if ((c.point - mesh_.point(x)).norm() <= kRoundOffRelative * model_.boundingBox().diagonal()) return true;
  return mesh::repositionVertex(mesh_, x, c.point, c.param, &geometry);
}

void ColumnRefiner::splitPaths() {
  std::set<int> wanted;
  for (const Column& c : columns_)
    if (!c.keep) wanted.insert(c.path.begin(), c.path.end());
  for (int id : wanted) {
    while (int(paths_[id].size()) - 1 < n_) {
      const Path& p = paths_[id];
      size_t best = 0;
      double bestLen = -1;
      for (size_t i = 0; i + 1 < p.size(); ++i) {
        double len = (mesh_.point(p[i + 1]) - mesh_.point(p[i])).norm();
        if (len > bestLen) {
          bestLen = len;
          best = i;
        }
      }
      Entity u = p[best], w = p[best + 1];
      Entity edge = mesh_.findEdge(u, w);
      GALM_CHECK(edge.valid(), "thin: a path edge is missing");
      auto [x, param] = closestOnEntity(model_, mesh_.classification(edge),
                                 0.5 * (mesh_.point(u) + mesh_.point(w)));
      std::optional<Entity> m = mesh::splitEdge(mesh_, edge, x, param);
      if (!m) {
        ++result_.refusedSplits;
        break;
      }
      ++result_.splitEdges;
      paths_.split(u, w, *m);
    }
  }
}
}  // namespace galm::thin
