#include "layers/RetriangulatedSurface.h"

#include <set>

#include "layers/LayerCollisions.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

// Identity of a node: a mesh vertex by its index, a curve node above the base apart from
// every vertex (as the collision check numbers them).
int64_t identityOf(const NodeKey& k) {
  return k.curve < 0 ? int64_t(k.level) : (int64_t(1) << 40) + int64_t(k.curve) * 4096 + k.level;
}

Vec3 pointOf(const mesh::Mesh& m, const std::vector<GrowthCurve>& curves, const NodeKey& k) {
  return k.curve < 0 ? m.point(Entity{Topo::Vertex, k.level}) : curves[size_t(k.curve)].nodes[size_t(k.level)];
}

}  // namespace

std::vector<SurfaceCrossing> findSurfaceCrossings(const mesh::Mesh& m,
                                                  const std::vector<GrowthCurve>& curves,
                                                  const RetriangulationPlans& plans,
                                                  int maxCrossings) {
  std::vector<CheckedTriangle> list;
  std::vector<int> faceOf;    // model face of each listed triangle
  std::vector<char> isNew;    // 1: a plan's new triangle
  auto add = [&](const std::array<NodeKey, 3>& keys, int face, bool fresh) {
    CheckedTriangle t;
    for (int i = 0; i < 3; ++i) {
      t.points[size_t(i)] = pointOf(m, curves, keys[size_t(i)]);
      t.nodes[size_t(i)] = identityOf(keys[size_t(i)]);
    }
    t.onFace = face;  // only crossings count: no clearance, no orientation
    list.push_back(t);
    faceOf.push_back(face);
    isNew.push_back(fresh ? 1 : 0);
  };
  std::set<Entity> removed;
  for (const FacePlan& p : plans.plans) {
    removed.insert(p.removedTriangles.begin(), p.removedTriangles.end());
    for (const auto& tri : p.fill) add(tri, p.face, true);
    for (const FootprintTriangle& f : p.footprint) add(f.keys, p.face, true);
  }
  if (list.empty()) return {};
  for (Entity t : m.entities(2)) {
    const EntityId on = m.classification(t);
    if (on.dim != 2 || removed.count(t)) continue;
    const auto v = m.vertices(t);
    add({NodeKey{-1, v[0].index}, NodeKey{-1, v[1].index}, NodeKey{-1, v[2].index}}, on.tag, false);
  }
  std::vector<SurfaceCrossing> out;
  for (const auto& [i, j] : findIntersectingTriangles(list, maxCrossings)) {
    if (!isNew[size_t(i)] && !isNew[size_t(j)]) continue;  // the old surface's own (checked before)
    const int a = isNew[size_t(i)] ? i : j, b = a == i ? j : i;
    const CheckedTriangle& t = list[size_t(a)];
    out.push_back(SurfaceCrossing{faceOf[size_t(a)], faceOf[size_t(b)],
                                  (t.points[0] + t.points[1] + t.points[2]) / 3.0});
  }
  return out;
}

}  // namespace galm::layers
