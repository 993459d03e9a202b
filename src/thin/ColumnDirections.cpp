// The plan of the rebuild: one diagonal per sub-quad with no cyclic wedge (thesis 12.3,
// Rule 1), waves to a free side and centroid splits where the mesh around fixes the sides
// (12.3.2).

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

void ColumnRefiner::routeWaves() {
  // In passes: every column with a fixed side looks for its route; those without one are
  // split at their centroids or left as they are, all at once; a left column may fix
  // sides of others (then the waves are routed again from scratch, since a wave may have
  // run through a column that now borders kept tets).
  for (int pass = 0; pass < 100; ++pass) {
    WaveGraph graph;
    for (const Column& c : columns_) graph.columns.push_back({c.type, !c.keep && !c.split});
    graph.across = [&](int ci, int s) { return across(ci, s); };
    WaveRouting routing = thin::routeWaves(graph);
    for (size_t ci = 0; ci < columns_.size(); ++ci) {
      const WaveStep& w = routing.steps[ci];
      Column& c = columns_[ci];
      std::tie(c.wave, c.entry, c.exit, c.next) = std::tie(w.wave, w.entry, w.exit, w.next);
    }
    result_.waves = routing.waves;
    // Every bounding side fixed (12.3.2): the column is split at its centroids instead,
    // which takes any sides (Fig. 12.12b); only a column whose top is not a triangle is
    // left. Splitting changes no side of another column, so the waves found stand.
    std::vector<int> left;
    for (int ci : routing.failed)
      if (!markSplit(ci)) left.push_back(ci);
    if (left.empty()) return;
    for (int ci : left)
      leave(ci, "next to tets that stay, with no path of columns to a free boundary side",
            result_.constrainedColumns);
    reclassifyAll();
  }
}

std::array<Entity, 4> ColumnRefiner::corners(const Column& c, int s, int level) const {
  const Path& x = paths_[c.path[s]];
  const Path& y = paths_[c.path[(s + 1) % 3]];
  return {x[level], x[level + 1], y[level], y[level + 1]};
}

bool ColumnRefiner::xFirst(const std::array<Entity, 4>& q, bool diagThroughMin) {
  Entity m = std::min({q[0], q[1], q[2], q[3]});
  bool minOnXFirstDiag = m == q[1] || m == q[2];
  return diagThroughMin == minOnXFirstDiag;
}

bool ColumnRefiner::diagThroughMinFor(const std::array<Entity, 4>& q, bool xFirstWanted) {
  Entity m = std::min({q[0], q[1], q[2], q[3]});
  bool minOnXFirstDiag = m == q[1] || m == q[2];
  return xFirstWanted == minOnXFirstDiag;
}

int ColumnRefiner::quadOf(const Column& c, int s, int k) const {
  GALM_CHECK(k < int(c.quad[s].size()) && c.quad[s][k] < int(quads_.size()),
             "thin: a column's quads were not registered");
  return c.quad[s][k];
}

void ColumnRefiner::registerQuads() {
  quads_.clear();
  std::map<std::array<Entity, 4>, int> byCorners;
  for (size_t ci = 0; ci < columns_.size(); ++ci) {
    Column& c = columns_[ci];
    if (c.keep) continue;
    for (int s = 0; s < 3; ++s) {
      c.quad[s].assign(n_, -1);
      for (int k = 0; k < n_; ++k) {
        std::array<Entity, 4> q = corners(c, s, k);
        std::array<Entity, 4> key = q;
        std::sort(key.begin(), key.end());
        auto [it, inserted] = byCorners.try_emplace(key, int(quads_.size()));
        if (inserted) quads_.push_back(Quad{});
        Quad& quad = quads_[it->second];
        c.quad[s][k] = it->second;
        quad.wedges.push_back({int(ci), k});
        if (c.type[s] == SideType::Boundary) quad.boundary = true;
        if (c.type[s] == SideType::Constrained) {
          // Fixed by the mesh around (a zigzag side: one diagonal per level).
          quad.fixed = true;
          quad.diagThroughMin = diagThroughMinFor(q, c.order[s][2 * k] == 0);
        }
        // Where two paths share their top (12.2.2), the third path must reach its top
        // before the second of them does, or the two sides would fold onto each other:
        // in the top quads between the third path and a shared one, it steps first.
        if (c.sharedTops == 1 && k == n_ - 1) {
          const Path& x = paths_[c.path[s]];
          const Path& y = paths_[c.path[(s + 1) % 3]];
          const Path& z = paths_[c.path[(s + 2) % 3]];
          bool xShared = x.back() == z.back(), yShared = y.back() == z.back();
          if (xShared != yShared && x.back() != y.back()) {
            quad.fixed = true;
            quad.diagThroughMin = diagThroughMinFor(q, /*x steps first*/ yShared);
          }
        }
      }
    }
  }
}

void ColumnRefiner::plan() {
  for (int round = 0; round < 50; ++round) {
    // Columns with a constrained side that is not a zigzag cannot be stacked here.
    bool changed = false;
    for (Column& c : columns_) {
      if (c.keep || c.wave >= 0 || c.split) continue;
      for (int s = 0; s < 3; ++s)
        if (c.type[s] == SideType::Constrained && kindOf(c.order[s]) != SideKind::Zigzag) {
          c.keep = true;
          c.why = "next to tets that stay";
          ++result_.constrainedColumns;
          changed = true;
          break;
        }
    }
    if (changed) {
      reclassifyAll();
      continue;
    }
    registerQuads();
    // One direction problem over every wedge (column, level) and every sub-quad.
    DirectionProblem problem;
    for (const Quad& q : quads_) problem.quads.push_back({q.diagThroughMin, q.fixed, q.boundary});
    // A split column takes whatever its sides get: for its neighbours, a free way out.
    for (const Column& c : columns_)
      if (!c.keep && c.split)
        for (int s = 0; s < 3; ++s)
          for (int q : c.quad[s]) problem.quads[q].boundary = true;
    std::vector<int> columnOfWedge;
    for (size_t ci = 0; ci < columns_.size(); ++ci) {
      // Waves sweep whole; split columns take any sides.
      if (columns_[ci].keep || columns_[ci].wave >= 0 || columns_[ci].split) continue;
      for (int k = 0; k < n_; ++k) {
        DirectionProblem::Wedge w;
        for (int s = 0; s < 3; ++s) {
          w.quad[s] = quadOf(columns_[ci], s, k);
          // xFirst == (diagThroughMin == minOnXFirstDiag): see xFirst().
          std::array<Entity, 4> q = corners(columns_[ci], s, k);
          Entity m = std::min({q[0], q[1], q[2], q[3]});
          w.sameSense[s] = m == q[1] || m == q[2];
        }
        problem.wedges.push_back(w);
        columnOfWedge.push_back(int(ci));
      }
    }
    DirectionResult resolved = resolveDirections(problem);
    result_.flippedQuads += resolved.flips;
    for (size_t q = 0; q < quads_.size(); ++q) quads_[q].diagThroughMin = problem.quads[q].value;
    std::set<int> badSet;
    for (int w : resolved.unresolved) badSet.insert(columnOfWedge[w]);
    std::vector<int> bad(badSet.begin(), badSet.end());
    if (bad.empty()) return;
    // Cyclic whatever the free quads: every quad that could help is fixed (Fig. 12.12).
    // (A split column's neighbours keep their sides; a column left is tets that stay.)
    bool leftAny = false;
    for (int ci : bad)
      if (!markSplit(ci)) {
        leave(ci, "its wedges stay cyclic whatever the free quads (12.3, Rule 1)",
              result_.cyclicColumns);
        leftAny = true;
      }
    if (leftAny) reclassifyAll();
  }
}

bool ColumnRefiner::markSplit(int ci) {
  Column& c = columns_[ci];
  if (c.sharedTops != 0 || c.wave >= 0) return false;
  for (int s = 0; s < 3; ++s)
    if (c.type[s] == SideType::Constrained &&
        (int(c.order[s].size()) != 2 * n_ || kindOf(c.order[s]) != SideKind::Zigzag))
      return false;
  c.split = true;
  return true;
}

void ColumnRefiner::leave(int ci, const char* why, int& counter) {
  columns_[ci].keep = true;
  columns_[ci].why = why;
  ++counter;
}

SideOrder ColumnRefiner::zigzagOf(const Column& c, int s) const {
  std::vector<bool> xf(n_);
  for (int k = 0; k < n_; ++k)
    xf[k] = xFirst(corners(c, s, k), quads_[quadOf(c, s, k)].diagThroughMin);
  return zigzagSide(xf);
}
}  // namespace galm::thin
