#include "surface/SurfaceFolds.h"

#include <algorithm>
#include <array>
#include <set>

#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::surface {

using mesh::Entity;
using mesh::Topo;

namespace {

// The sum of the face's normals at the vertices: Gmsh's reference for a triangle's side.
Vec3 referenceNormal(int face, const std::array<Entity, 3>& v, const FaceNormalAt& normal) {
  return normal(face, v[0]) + normal(face, v[1]) + normal(face, v[2]);
}

// True if triangle (a, b, c) of `face` points against its reference normal.
bool foldedAs(const mesh::Mesh& m, int face, const std::array<Entity, 3>& v, const FaceNormalAt& normal) {
  const Vec3 n = (m.point(v[1]) - m.point(v[0])).cross(m.point(v[2]) - m.point(v[0]));
  return n.dot(referenceNormal(face, v, normal)) < 0.0;
}

std::array<Entity, 3> cornersOf(const mesh::Mesh& m, Entity t) {
  const mesh::EntityList v = m.vertices(t);
  return {v[0], v[1], v[2]};
}

// The swap of edge `e` of folded triangle `t`, if it unfolds every triangle it replaces:
// the smaller quality of the two new triangles, or -1 if the swap is not possible or does
// not unfold them. The new triangles are those swapSurfaceEdge makes, (a, d, c) and
// (d, b, c) for t = (a, b, c) and its neighbour (b, a, d).
double unfoldingSwap(const mesh::Mesh& m, Entity t, Entity e, const FaceNormalAt& normal) {
  const EntityId on = m.classification(t);
  if (m.classification(e) != on) return -1;  // on a model edge: the boundary stays
  const auto up = m.up(e);
  if (up.size() != 2) return -1;
  const Entity other = up[0] == t ? up[1] : up[0];
  if (other.topo != Topo::Triangle || m.classification(other) != on) return -1;
  const std::array<Entity, 3> v = cornersOf(m, t), w = cornersOf(m, other);
  const Entity e0 = m.down(e, 0), e1 = m.down(e, 1);
  int k = 0;  // t runs v[k] -> v[k+1] along the edge
  while (!((v[k] == e0 && v[(k + 1) % 3] == e1) || (v[k] == e1 && v[(k + 1) % 3] == e0))) ++k;
  const Entity a = v[k], b = v[(k + 1) % 3], c = v[(k + 2) % 3];
  Entity d;
  for (Entity x : w)
    if (x != a && x != b) d = x;
  if (!d.valid() || d == c || m.findEdge(c, d).valid()) return -1;
  const std::array<Entity, 3> n1{a, d, c}, n2{d, b, c};
  for (const auto& n : {n1, n2}) {
    const Vec3 side = (m.point(n[1]) - m.point(n[0])).cross(m.point(n[2]) - m.point(n[0]));
    if (!(side.dot(referenceNormal(on.tag, n, normal)) > 0.0)) return -1;
  }
  return std::min(mesh::triangleQuality(m.point(a), m.point(d), m.point(c)),
                  mesh::triangleQuality(m.point(d), m.point(b), m.point(c)));
}

}  // namespace

bool isFolded(const mesh::Mesh& m, Entity t, const FaceNormalAt& normal) {
  const EntityId on = m.classification(t);
  return on.dim == 2 && foldedAs(m, on.tag, cornersOf(m, t), normal);
}

std::vector<Entity> foldedTriangles(const mesh::Mesh& m, const FaceNormalAt& normal) {
  std::vector<Entity> out;
  for (Entity t : m.entities(2))
    if (t.topo == Topo::Triangle && isFolded(m, t, normal)) out.push_back(t);
  return out;
}

FoldStats unfoldTriangles(mesh::Mesh& m, const FaceNormalAt& normal, const FoldOptions& options) {
  FoldStats stats;
  std::vector<Entity> folded = foldedTriangles(m, normal);
  stats.folded = int(folded.size());
  mesh::ModifyOptions modify;
  modify.maxNormalTurnDegrees = 180.0;      // a fold turns by 180: the face normal decides
  modify.swapRequiresImprovement = false;  // unfolding is the improvement
  for (int pass = 0; pass < options.passes && !folded.empty(); ++pass) {
    int made = 0;
    for (Entity t : folded) {
      if (!m.alive(t) || !isFolded(m, t, normal)) continue;  // replaced by an earlier swap
      Entity best;
      double bestQuality = -1;
      for (int i = 0; i < 3; ++i) {
        const std::array<Entity, 3> v = cornersOf(m, t);
        const Entity e = m.findEdge(v[i], v[(i + 1) % 3]);
        const double q = e.valid() ? unfoldingSwap(m, t, e, normal) : -1;
        if (q > bestQuality) bestQuality = q, best = e;
      }
      if (best.valid() && mesh::swapEdge(m, best, modify)) ++made;
    }
    stats.swaps += made;
    folded = foldedTriangles(m, normal);
    if (made == 0) break;
  }
  stats.left = int(folded.size());
  std::set<int> faces;
  for (Entity t : folded) faces.insert(m.classification(t).tag);
  stats.facesLeft.assign(faces.begin(), faces.end());
  return stats;
}

}  // namespace galm::surface
