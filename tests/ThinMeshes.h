#pragma once
/// \file ThinMeshes.h
/// Meshes of thin models built in code for the thin-section tests: a base triangulation
/// whose vertices are mapped to both walls, each prism between them split into 3 tets, and
/// every entity classified on the model entity it lies on.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "common/Predicates.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/ThinTopology.h"
#include "thin/WedgeSweep.h"

namespace galm::thin::test {

/// The model entity (lowest dimension first) that point p lies on within eps, given that
/// its vertices are classified on `ends` (empty for a vertex); region 0 if none.
inline EntityId locate(const model::Model& model, const ModelClosure& closure, const Vec3& p,
                       const std::vector<EntityId>& ends, double eps, Vec2* param = nullptr) {
  if (ends.empty())
    for (int v = 0; v < model.count(0); ++v)
      if ((model.vertexPoint(v) - p).norm() < eps) return {0, v};
  for (int e = 0; e < model.count(1); ++e) {
    bool ok = true;
    for (EntityId x : ends) {
      const auto& b = model.boundary({1, e});
      ok &= x == EntityId{1, e} || (x.dim == 0 && std::find(b.begin(), b.end(), x.tag) != b.end());
    }
    if (!ok) continue;
    model::ClosestPoint c = model.closestPointOnEdge(e, p);
    if ((c.point - p).norm() < eps) {
      if (param) *param = c.param;
      return {1, e};
    }
  }
  for (int f = 0; f < model.count(2); ++f) {
    bool ok = true;
    for (EntityId x : ends) ok &= closure.onClosure(x, f);
    if (!ok) continue;
    model::ClosestPoint c = model.closestPointOnFace(f, p);
    if ((c.point - p).norm() < eps) {
      if (param) *param = c.param;
      return {2, f};
    }
  }
  return {3, 0};
}

/// Classifies every edge and boundary face of m on the model entity its middle lies on
/// (within eps), given its vertices' classification; the rest stays in region 0.
inline void classifyEdgesAndFaces(mesh::Mesh& m, const model::Model& model,
                                  const ModelClosure& closure, double eps) {
  using mesh::Entity;
  for (Entity e : m.entities(1)) {
    Entity a = m.down(e, 0), b = m.down(e, 1);
    EntityId on = locate(model, closure, 0.5 * (m.point(a) + m.point(b)),
                         {m.classification(a), m.classification(b)}, eps);
    m.reclassify(e, on.dim == 0 ? EntityId{3, 0} : on);
  }
  for (Entity f : m.entities(2)) {
    if (m.up(f).size() != 1) continue;
    mesh::EntityList fv = m.vertices(f);
    Vec3 c = (m.point(fv[0]) + m.point(fv[1]) + m.point(fv[2])) / 3.0;
    EntityId on = locate(model, closure, c,
                         {m.classification(fv[0]), m.classification(fv[1]), m.classification(fv[2])},
                         eps);
    if (on.dim == 1) on = {3, 0};
    m.reclassify(f, on);
  }
}

/// A one-element-thick mesh between two walls: vertex i of the base triangulation `tris`
/// sits at lower[i] and upper[i]; each prism is split by the diagonal through the smallest
/// vertex id of every lateral quad (a valid choice for every prism).
/// `lowerOf` (optional) maps base vertex i to the lower vertex it uses: base vertices that
/// map to one lower vertex share their opposite vertex (the prisms between them lose a
/// vertical edge and keep 2 tets: the triangle configuration of 12.2.2).
inline mesh::Mesh extrudedMesh(const model::Model& model, const std::vector<Vec3>& lower,
                               const std::vector<Vec3>& upper,
                               const std::vector<std::array<int, 3>>& tris, double eps,
                               std::vector<int> lowerOf = {}) {
  using mesh::Entity;
  using mesh::Topo;
  mesh::Mesh m;
  ModelClosure closure(model);
  const int n = int(lower.size());
  if (lowerOf.empty())
    for (int i = 0; i < n; ++i) lowerOf.push_back(i);
  // A shared lower vertex gets the largest id of the lower ones, so that no quad's
  // diagonal (through its smallest id) ends at it: the paths meeting there step last.
  std::vector<int> order;
  for (int i = 0; i < n; ++i)
    if (lowerOf[i] == i && std::count(lowerOf.begin(), lowerOf.end(), i) == 1) order.push_back(i);
  for (int i = 0; i < n; ++i)
    if (lowerOf[i] == i && std::count(lowerOf.begin(), lowerOf.end(), i) > 1) order.push_back(i);
  std::vector<Entity> v(2 * n);
  auto make = [&](const Vec3& p) {
    Vec2 uv = Vec2::Zero();
    EntityId on = locate(model, closure, p, {}, eps, &uv);
    return m.createVertex(p, on, uv);
  };
  for (int i : order) v[i] = make(lower[i]);
  for (int i = 0; i < n; ++i) v[n + i] = make(upper[i]);
  for (const auto& t : tris) {
    std::array<Entity, 3> lo{v[lowerOf[t[0]]], v[lowerOf[t[1]]], v[lowerOf[t[2]]]},
        hi{v[n + t[0]], v[n + t[1]], v[n + t[2]]};
    if (lo[0] == lo[1] && lo[1] == lo[2]) {  // the prism is a tet (the master tetrahedron)
      std::array<Entity, 4> tv{hi[0], hi[1], hi[2], lo[0]};
      if (orient3d(m.point(tv[0]), m.point(tv[1]), m.point(tv[2]), m.point(tv[3])) < 0)
        std::swap(tv[0], tv[1]);
      m.buildEntity(Topo::Tet, {3, 0}, tv);
      continue;
    }
    SideOrder side[3];
    for (int s = 0; s < 3; ++s) {
      int x = s, y = (s + 1) % 3;
      Entity q[4] = {hi[x], lo[x], hi[y], lo[y]};
      Entity mn = *std::min_element(q, q + 4);
      bool xFirst = mn == lo[x] || mn == hi[y];  // diagonal (x1, y0) holds the minimum
      side[s] = xFirst ? SideOrder{0, 1} : SideOrder{1, 0};
    }
    auto sweep = sweepOrder(side[0], side[1], side[2], {1, 1, 1});
    if (!sweep) throw std::logic_error("extrudedMesh: a cyclic prism");
    for (const auto& tet : sweepTets(*sweep)) {
      std::array<Entity, 4> tv;
      // The sweep climbs from the upper triangle to the lower one, so that paths sharing a
      // lower vertex meet at the end of the sweep.
      for (int i = 0; i < 4; ++i) tv[i] = tet[i][1] == 0 ? hi[tet[i][0]] : lo[tet[i][0]];
      if (tv[3] == tv[0] || tv[3] == tv[1] || tv[3] == tv[2]) continue;  // a shared lower vertex
      if (orient3d(m.point(tv[0]), m.point(tv[1]), m.point(tv[2]), m.point(tv[3])) < 0)
        std::swap(tv[0], tv[1]);
      m.buildEntity(Topo::Tet, {3, 0}, tv);
    }
  }
  classifyEdgesAndFaces(m, model, closure, eps);
  return m;
}

/// A mesh between two walls whose vertical edge paths have `levels[i]` edges each (vertex i
/// of the base triangulation: points from lower[i] to upper[i], evenly). In each prism the
/// steps of its three paths are taken in the order of their middles (step k of a path of n
/// edges at (k + 1/2) / n), ties by base vertex id: a sweep (WedgeSweep.h) whose order on
/// every side depends only on that side's two paths, so the prisms conform. Paths with
/// equal counts make zigzag sides.
inline mesh::Mesh steppedMesh(const model::Model& model, const std::vector<Vec3>& lower,
                              const std::vector<Vec3>& upper, const std::vector<int>& levels,
                              const std::vector<std::array<int, 3>>& tris, double eps) {
  using mesh::Entity;
  using mesh::Topo;
  mesh::Mesh m;
  ModelClosure closure(model);
  std::vector<std::vector<Entity>> path(lower.size());
  for (size_t i = 0; i < lower.size(); ++i)
    for (int k = 0; k <= levels[i]; ++k) {
      Vec3 p = lower[i] + (upper[i] - lower[i]) * (double(k) / levels[i]);
      Vec2 uv = Vec2::Zero();
      EntityId on = locate(model, closure, p, {}, eps, &uv);
      path[i].push_back(m.createVertex(p, on, uv));
    }
  for (const auto& t : tris) {
    std::vector<std::pair<double, int>> steps;  // (middle, corner), ties by base id
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < levels[t[c]]; ++k) steps.push_back({(k + 0.5) / levels[t[c]], c});
    std::sort(steps.begin(), steps.end(), [&](const auto& x, const auto& y) {
      return x.first != y.first ? x.first < y.first : t[x.second] < t[y.second];
    });
    std::vector<int> sweep;
    for (const auto& st : steps) sweep.push_back(st.second);
    for (const auto& tet : sweepTets(sweep)) {
      std::array<Entity, 4> tv;
      for (int i = 0; i < 4; ++i) tv[i] = path[t[tet[i][0]]][tet[i][1]];
      if (orient3d(m.point(tv[0]), m.point(tv[1]), m.point(tv[2]), m.point(tv[3])) < 0)
        std::swap(tv[0], tv[1]);
      m.buildEntity(Topo::Tet, {3, 0}, tv);
    }
  }
  classifyEdgesAndFaces(m, model, closure, eps);
  return m;
}

/// A structured triangulation of an (nx x ny) grid of points, index i + (nx + 1) j, with
/// alternating diagonals; `periodicX` joins the last column to the first.
inline std::vector<std::array<int, 3>> gridTriangles(int nx, int ny, bool periodicX = false) {
  std::vector<std::array<int, 3>> t;
  int cols = periodicX ? nx : nx + 1;
  auto id = [&](int i, int j) { return (i % cols) + cols * j; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, c, d});
      }
    }
  return t;
}

}  // namespace galm::thin::test
