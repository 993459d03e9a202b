// The rebuild of planned columns as stacked wedges: their new tets, checked (all positive,
// none flatter than the column's), then put in the mesh.

#include "common/Thresholds.h"
#include "thin/ColumnRefiner.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "common/Check.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "thin/CentroidSplit.h"
#include "thin/DiagonalDirections.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

std::optional<SideOrder> ColumnRefiner::orderFromStrip(const Column& c, int s,
                                        const std::set<std::array<Entity, 3>>& strip) const {
  const Path& x = paths_[c.path[s]];
  const Path& y = paths_[c.path[(s + 1) % 3]];
  const int nx = int(x.size()) - 1, ny = int(y.size()) - 1;
  auto has = [&](Entity p, Entity q, Entity r) {
    std::array<Entity, 3> t{p, q, r};
    std::sort(t.begin(), t.end());
    return strip.count(t) > 0;
  };
  SideOrder order;
  int i = 0, j = 0;
  while (i + j < nx + ny) {
    if (i < nx && x[i + 1] == y[j]) order.push_back(0), ++i;
    else if (j < ny && y[j + 1] == x[i]) order.push_back(1), ++j;
    else if (i < nx && has(x[i], x[i + 1], y[j])) order.push_back(0), ++i;
    else if (j < ny && has(x[i], y[j], y[j + 1])) order.push_back(1), ++j;
    else return std::nullopt;
  }
  return order;
}

std::optional<std::array<SideOrder, 3>> ColumnRefiner::waveSides(const Column& c, const SideOrder& entry) const {
  const int third = 3 - c.entry - c.exit;
  const SideOrder fixedThird = c.type[third] == SideType::Constrained ? c.order[third] : zigzagOf(c, third);
  const int e0 = c.entry, e1 = (c.entry + 1) % 3, t0 = third, t1 = (third + 1) % 3;
  int m = (e0 == t0 || e0 == t1) ? e0 : e1;
  int u = m == e0 ? e1 : e0, w = m == t0 ? t1 : t0;
  auto segments = [&](const SideOrder& side, bool mIsFirst) {
    std::vector<int> seg(n_ + 1, 0);  // other-path steps before each common-path step
    int at = 0;
    for (uint8_t step : side) {
      bool isM = (step == 0) == mIsFirst;
      if (isM) ++at;
      else ++seg[at];
    }
    return seg;
  };
  std::vector<int> su = segments(entry, m == e0), sw = segments(fixedThird, m == t0);
  std::vector<int> sweep;
  for (int i = 0; i <= n_; ++i) {
    int a = su[i], b = sw[i];
    while (a > 0 || b > 0) {
      if (a > 0) sweep.push_back(u), --a;
      if (b > 0) sweep.push_back(w), --b;
    }
    if (i < n_) sweep.push_back(m);
  }
  if (int(sweep.size()) != 3 * n_) return std::nullopt;
  std::array<SideOrder, 3> sides;
  for (int s = 0; s < 3; ++s) sides[s] = sideOf(sweep, s, (s + 1) % 3);
  if (sides[c.entry] != entry || sides[third] != fixedThird) return std::nullopt;
  return sides;
}

std::optional<ColumnPlan> ColumnRefiner::planColumn(const Column& c,
                               const std::optional<std::array<SideOrder, 3>>& given) {
  std::array<SideOrder, 3> sides;
  if (given) sides = *given;
  else
    for (int s = 0; s < 3; ++s) sides[s] = zigzagOf(c, s);
  std::optional<std::vector<int>> sweep = sweepOrder(sides[0], sides[1], sides[2], {n_, n_, n_});
  if (!sweep) return std::nullopt;
  const Path* p[3] = {&paths_[c.path[0]], &paths_[c.path[1]], &paths_[c.path[2]]};
  ColumnPlan plan;
  double sign = 0;
  for (const auto& t : sweepTets(*sweep)) {
    std::array<Entity, 4> v;
    for (int i = 0; i < 4; ++i) v[i] = (*p[t[i][0]])[t[i][1]];
    // The new vertex is already in the triangle where paths share their top: no tet.
    if (v[3] == v[0] || v[3] == v[1] || v[3] == v[2]) continue;
    double o = orient3d(target(v[0]), target(v[1]), target(v[2]), target(v[3]));
    if (o == 0) return std::nullopt;
    // No flatter tets than the column had (or 170 degrees).
    if (mesh::tetMaxDihedralAngle(target(v[0]), target(v[1]), target(v[2]), target(v[3])) >
        worstAllowed(c))
      return std::nullopt;
    if (sign == 0) sign = o;
    if ((o > 0) != (sign > 0)) return std::nullopt;
    if (o < 0) std::swap(v[0], v[1]);
    plan.tets.push_back(v);
  }
  for (int s = 0; s < 3; ++s) {
    if (c.type[s] != SideType::Boundary) continue;
    const Path& x = *p[s];
    const Path& y = *p[(s + 1) % 3];
    int i = 0, j = 0;
    for (uint8_t step : sides[s]) {
      std::array<Entity, 3> tri{x[i], y[j], step == 0 ? x[i + 1] : y[j + 1]};
      (step == 0 ? i : j)++;
      if (tri[2] != tri[0] && tri[2] != tri[1]) plan.boundaryTris.push_back({c.boundaryFace[s], tri});
    }
  }
  if (c.wave >= 0) {
    const Path& x = *p[c.exit];
    const Path& y = *p[(c.exit + 1) % 3];
    int i = 0, j = 0;
    for (uint8_t step : sides[c.exit]) {
      std::array<Entity, 3> tri{x[i], y[j], step == 0 ? x[i + 1] : y[j + 1]};
      (step == 0 ? i : j)++;
      std::sort(tri.begin(), tri.end());
      plan.exitStrip.insert(tri);
    }
  }
  return plan;
}

std::optional<ColumnPlan> ColumnRefiner::planSplit(int ci) {
  Column& c = columns_[ci];
  std::array<Entity, 3> base, top;
  for (int k = 0; k < 3; ++k) {
    base[k] = paths_[c.path[k]].front();
    top[k] = paths_[c.path[k]].back();
  }
  Entity baseFace = mesh_.findEntity(Topo::Triangle, base);
  Entity topFace = mesh_.findEntity(Topo::Triangle, top);
  if (!baseFace.valid() || !topFace.valid() || mesh_.classification(baseFace).dim != 2 ||
      mesh_.classification(topFace).dim != 2)
    return std::nullopt;
  if (c.z.empty()) {
    auto centroid = [&](const std::array<Entity, 3>& v) {
      return (target(v[0]) + target(v[1]) + target(v[2])) / 3.0;
    };
    EntityId onBase = mesh_.classification(baseFace), onTop = mesh_.classification(topFace);
    auto [z0, uv0] = closestOnEntity(model_, onBase, centroid(base));
    auto [zn, uvn] = closestOnEntity(model_, onTop, centroid(top));
    c.z.push_back(mesh_.createVertex(z0, onBase, uv0));
    for (int k = 1; k < n_; ++k) c.z.push_back(mesh_.createVertex(z0 + levels_[k] * (zn - z0), c.region));
    c.z.push_back(mesh_.createVertex(zn, onTop, uvn));
  }
  std::array<SideOrder, 3> outer;
  for (int s = 0; s < 3; ++s)
    outer[s] = c.type[s] == SideType::Constrained ? c.order[s] : zigzagOf(c, s);
  std::optional<CentroidSplitSides> sides = centroidSplitSides(outer, n_);
  if (!sides) return std::nullopt;
  if (zPath_.count(ci) == 0) zPath_[ci] = paths_.add(c.z);
  ColumnPlan plan;
  for (int i = 0; i < 3; ++i) {
    Column sub;
    sub.path = {c.path[i], c.path[(i + 1) % 3], zPath_[ci]};
    sub.type = {c.type[i], SideType::Shared, SideType::Shared};
    sub.boundaryFace = {c.boundaryFace[i], -1, -1};
    sub.tets = c.tets;  // for worstAllowed
    sub.region = c.region;
    std::optional<ColumnPlan> part = planColumn(sub, sides->sides[i]);
    if (!part) return std::nullopt;
    plan.tets.insert(plan.tets.end(), part->tets.begin(), part->tets.end());
    plan.boundaryTris.insert(plan.boundaryTris.end(), part->boundaryTris.begin(),
                             part->boundaryTris.end());
    plan.boundaryTris.push_back(
        {mesh_.classification(baseFace).tag, {base[i], base[(i + 1) % 3], c.z.front()}});
    plan.boundaryTris.push_back(
        {mesh_.classification(topFace).tag, {top[i], top[(i + 1) % 3], c.z.back()}});
  }
  plan.replacedFaces = {baseFace, topFace};
  return plan;
}

double ColumnRefiner::worstAllowed(const Column& c) const {
  double worst = kFillMaxDihedralDeg;
  for (Entity t : c.tets) {
    mesh::EntityList v = mesh_.vertices(t);
    worst = std::max(worst, mesh::tetMaxDihedralAngle(mesh_.point(v[0]), mesh_.point(v[1]),
                                                      mesh_.point(v[2]), mesh_.point(v[3])));
  }
  return worst;
}

Vec3 ColumnRefiner::target(Entity v) const {
  auto it = targets_.find(v);
  return it == targets_.end() ? mesh_.point(v) : it->second.first;
}

void ColumnRefiner::computeTargets() {
  targets_.clear();
  for (const Column& c : columns_) {
    if (c.keep) continue;
    for (int id : c.path) {
      const Path& p = paths_[id];
      const Vec3 a = mesh_.point(p.front()), b = mesh_.point(p.back());
      for (int k = 1; k < n_; ++k) {
        if (targets_.count(p[k])) continue;
        targets_[p[k]] = closestOnEntity(model_, mesh_.classification(p[k]), a + levels_[k] * (b - a));
      }
    }
  }
}

void ColumnRefiner::rebuild() {
  for (int round = 0; round < 20; ++round) {
    computeTargets();
    std::vector<std::pair<int, ColumnPlan>> plans;
    std::set<Entity> planned;
    bool dropped = false;
    for (size_t ci = 0; ci < columns_.size(); ++ci) {
      if (columns_[ci].keep || columns_[ci].wave >= 0) continue;
      std::optional<ColumnPlan> plan =
          columns_[ci].split ? planSplit(int(ci)) : planColumn(columns_[ci]);
      if (!plan) {
        leave(int(ci), "a rebuilt tet would be inverted or flatter than the column's",
              result_.invalidColumns);
        dropped = true;
        continue;
      }
      for (Entity t : columns_[ci].tets) planned.insert(t);
      plans.emplace_back(int(ci), std::move(*plan));
    }
    // Waves, each from its first column (the one next to the fixed side) to the end.
    std::set<int> isNext;
    for (const Column& c : columns_)
      if (!c.keep && c.wave >= 0 && c.next >= 0) isNext.insert(c.next);
    for (size_t ci = 0; ci < columns_.size(); ++ci) {
      if (columns_[ci].keep || columns_[ci].wave < 0 || isNext.count(int(ci))) continue;
      std::vector<std::pair<int, ColumnPlan>> wavePlans;
      std::optional<SideOrder> entry = columns_[ci].order[columns_[ci].entry];
      bool ok = true;
      for (int at = int(ci); at >= 0 && ok; at = columns_[at].next) {
        const Column& c = columns_[at];
        // A column of the wave left on an earlier round breaks the wave.
        if (c.keep) {
          ok = false;
          break;
        }
        std::optional<std::array<SideOrder, 3>> sides = entry ? waveSides(c, *entry) : std::nullopt;
        std::optional<ColumnPlan> plan = sides ? planColumn(c, sides) : std::nullopt;
        if (!plan) {
          ok = false;
          break;
        }
        if (c.next >= 0) {
          const Column& n = columns_[c.next];
          entry = orderFromStrip(n, n.entry, plan->exitStrip);
        }
        wavePlans.emplace_back(at, std::move(*plan));
      }
      if (!ok) {
        for (int at = int(ci); at >= 0; at = columns_[at].next)
          if (!columns_[at].keep)
            leave(at, "its wave could not be swept with valid tets", result_.invalidColumns);
        dropped = true;
        continue;
      }
      for (auto& [at, plan] : wavePlans) {
        for (Entity t : columns_[at].tets) planned.insert(t);
        plans.emplace_back(at, std::move(plan));
      }
    }
    // Tets that stay must stay valid where their vertices move.
    if (!dropped) {
      for (const auto& [v, tp] : targets_)
        for (Entity t : tetsAround(mesh_, v)) {
          if (planned.count(t)) continue;
          mesh::EntityList tv = mesh_.vertices(t);
          if (orient3d(target(tv[0]), target(tv[1]), target(tv[2]), target(tv[3])) <= 0) {
            auto it = columnOfTet_.find(t);
            for (Entity x : tv)
              for (Entity u : tetsAround(mesh_, x))
                if (auto c = columnOfTet_.find(u); c != columnOfTet_.end() &&
                                                   !columns_[c->second].keep) {
                  leave(c->second, "moving its path nodes would invert a tet that stays",
                        result_.invalidColumns);
                  dropped = true;
                }
            (void)it;
          }
        }
    }
    if (dropped) {
      reclassifyAll();
      // The plan's constraints changed: plan again (cheap) before building.
      plan();
      continue;
    }
    commit(plans);
    break;
  }
  // The centroid paths of split columns that were not rebuilt in the end go again.
  for (Column& c : columns_)
    if (c.split)
      for (Entity v : c.z)
        if (mesh_.alive(v) && mesh_.up(v).empty()) mesh_.destroy(v);
}

void ColumnRefiner::commit(const std::vector<std::pair<int, ColumnPlan>>& plans) {
  // Remove the old tets and the lateral faces and edges nothing uses any more; the
  // path vertices stay.
  std::vector<Entity> faces, edges;
  for (const auto& [ci, plan] : plans)
    for (Entity t : columns_[ci].tets) {
      for (Entity f : mesh_.downs(t)) faces.push_back(f);
      mesh_.destroy(t);
    }
  // Old boundary strips on the side walls go too (they are re-made below).
  std::set<Entity> keepFaces;
  for (Entity f : faces) {
    if (!mesh_.alive(f) || !mesh_.up(f).empty()) continue;
    EntityId on = mesh_.classification(f);
    bool lateral = on.dim == 3 || isLateralBoundary(f, plans);
    if (!lateral) continue;
    for (Entity e : mesh_.downs(f)) edges.push_back(e);
    mesh_.destroy(f);
  }
  for (Entity e : edges)
    if (mesh_.alive(e) && mesh_.up(e).empty() && !isPathEdge(e)) mesh_.destroy(e);
  for (const auto& [ci, plan] : plans)
    for (Entity f : plan.replacedFaces)
      if (mesh_.alive(f) && mesh_.up(f).empty()) mesh_.destroy(f);
  for (const auto& [v, tp] : targets_) mesh_.setPoint(v, tp.first, tp.second);
  for (const auto& [ci, plan] : plans) {
    for (const auto& [face, tri] : plan.boundaryTris) {
      Entity t = mesh_.findEntity(Topo::Triangle, tri);
      if (!t.valid()) mesh_.buildEntity(Topo::Triangle, EntityId{2, face}, tri);
    }
    for (const auto& tet : plan.tets) mesh_.buildEntity(Topo::Tet, columns_[ci].region, tet);
    ++result_.rebuiltColumns;
    if (columns_[ci].split) ++result_.centroidSplits;
  }
}

bool ColumnRefiner::isLateralBoundary(Entity f, const std::vector<std::pair<int, ColumnPlan>>& plans) {
  // A boundary face whose vertices all lie on the paths of one column's boundary side.
  if (lateralFaces_.empty())
    for (const auto& [ci, plan] : plans) {
      const Column& c = columns_[ci];
      for (int s = 0; s < 3; ++s) {
        if (c.type[s] != SideType::Boundary) continue;
        const Path& x = paths_[c.path[s]];
        const Path& y = paths_[c.path[(s + 1) % 3]];
        int i = 0, j = 0;
        for (uint8_t step : c.order[s]) {
          Entity tri[3] = {x[i], y[j], step == 0 ? x[i + 1] : y[j + 1]};
          (step == 0 ? i : j)++;
          if (tri[2] != tri[0] && tri[2] != tri[1])
            lateralFaces_.insert(mesh_.findEntity(Topo::Triangle, tri));
        }
      }
    }
  return lateralFaces_.count(f) > 0;
}

bool ColumnRefiner::isPathEdge(Entity e) {
  if (pathEdges_.empty())
    for (const Column& c : columns_)
      for (int id : c.path)
        for (size_t i = 0; i + 1 < paths_[id].size(); ++i)
          pathEdges_.insert(mesh_.findEdge(paths_[id][i], paths_[id][i + 1]));
  return pathEdges_.count(e) > 0;
}
}  // namespace galm::thin
