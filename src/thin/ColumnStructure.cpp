// A column's tets and side triangulations on the current mesh, and the type of each side.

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

void ColumnRefiner::collectColumns(bool split) {
  columnOfTet_.clear();
  std::vector<char> valid(columns_.size(), 0);
  for (size_t ci = 0; ci < columns_.size(); ++ci) {
    Column& c = columns_[ci];
    if (c.keep) continue;
    std::set<Entity> verts;
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      int edges = int(paths_[c.path[k]].size()) - 1;
      ok &= split ? edges == n_ : edges >= 1 && edges <= n_;
      for (Entity v : paths_[c.path[k]]) verts.insert(v);
    }
    std::set<Entity> tets;
    if (ok)
      for (Entity v : verts)
        for (Entity t : tetsAround(mesh_, v)) {
          if (mesh_.alive(t) && t.topo == Topo::Tet) {
            bool inside = true;
            for (Entity x : mesh_.vertices(t)) inside &= verts.count(x) > 0;
            if (inside) tets.insert(t);
          }
        }
    c.tets.assign(tets.begin(), tets.end());
    valid[ci] = ok && wedgeStructure(c);
  }
  // Columns seen from both walls, or from two base triangles, overlap: the first keeps
  // the tets. A column whose tets all belong to kept columns is the same volume seen
  // again and is dropped; one with tets of its own is left as it is (and constrains).
  for (size_t ci = 0; ci < columns_.size(); ++ci) {
    if (!valid[ci]) continue;
    bool overlap = false;
    for (Entity t : columns_[ci].tets) overlap = overlap || columnOfTet_.count(t);
    if (overlap) {
      valid[ci] = 0;
      continue;
    }
    for (Entity t : columns_[ci].tets) columnOfTet_[t] = int(ci);
  }
  for (size_t ci = 0; ci < columns_.size(); ++ci) {
    Column& c = columns_[ci];
    if (c.keep || valid[ci]) continue;
    c.keep = true;
    bool covered = !c.tets.empty();
    for (Entity t : c.tets) covered = covered && columnOfTet_.count(t);
    if (covered) {
      c.dropped = true;
    } else {
      ++result_.notWedgeColumns;
      c.why = "its tets do not form a stack of wedges between the two walls";
    }

  }
  // Side types need every column's tets.
  for (size_t ci = 0; ci < columns_.size(); ++ci)
    if (!columns_[ci].keep) classifySides(int(ci));
}

bool ColumnRefiner::sameSide(const Column& a, int t, const Column& b, int s) const {
  const Path& a0 = paths_[a.path[t]];
  const Path& a1 = paths_[a.path[(t + 1) % 3]];
  const Path& b0 = paths_[b.path[s]];
  const Path& b1 = paths_[b.path[(s + 1) % 3]];
  auto same = [](const Path& x, const Path& y) {
    return (x.front() == y.front() && x.back() == y.back()) ||
           (x.front() == y.back() && x.back() == y.front());
  };
  return (same(a0, b0) && same(a1, b1)) || (same(a0, b1) && same(a1, b0));
}

std::pair<int, int> ColumnRefiner::across(int ci, int s) const {
  const Column& c = columns_[ci];
  for (Entity t0 : tetsAround(mesh_, paths_[c.path[s]].front()))
    if (auto it = columnOfTet_.find(t0); it != columnOfTet_.end() && it->second != ci) {
      const Column& o = columns_[it->second];
      for (int t = 0; t < 3; ++t)
        if (sameSide(o, t, c, s)) return {it->second, t};
    }
  return {-1, -1};
}

bool ColumnRefiner::wedgeStructure(Column& c) {
  int total = 0;
  for (int k = 0; k < 3; ++k) total += int(paths_[c.path[k]].size()) - 1;
  // Each shared top removes the one tet of the sweep that would be flat.
  if (c.tets.empty() || int(c.tets.size()) != total - c.sharedTops) return false;
  c.region = mesh_.classification(c.tets[0]);
  std::map<Entity, int> uses;
  for (Entity t : c.tets) {
    if (mesh_.classification(t) != c.region) return false;
    for (Entity f : mesh_.downs(t)) ++uses[f];
  }
  for (int s = 0; s < 3; ++s) {
    const Path& x = paths_[c.path[s]];
    const Path& y = paths_[c.path[(s + 1) % 3]];
    SideOrder order;
    const int nx = int(x.size()) - 1, ny = int(y.size()) - 1;
    int i = 0, j = 0;
    while (i + j < nx + ny) {
      auto inStrip = [&](Entity p, Entity q, Entity r) {
        Entity tri[3] = {p, q, r};
        Entity f = mesh_.findEntity(Topo::Triangle, tri);
        return f.valid() && uses.count(f) && uses[f] == 1;
      };
      if (i < nx && x[i + 1] == y[j]) {  // paths meeting at a shared top: no triangle
        order.push_back(0);
        ++i;
      } else if (j < ny && y[j + 1] == x[i]) {
        order.push_back(1);
        ++j;
      } else if (i < nx && inStrip(x[i], x[i + 1], y[j])) {
        order.push_back(0);
        ++i;
      } else if (j < ny && inStrip(x[i], y[j], y[j + 1])) {
        order.push_back(1);
        ++j;
      } else {
        return false;
      }
    }
    c.order[s] = order;
  }
  return true;
}

void ColumnRefiner::classifySides(int ci) {
  Column& c = columns_[ci];
  for (int s = 0; s < 3; ++s) {
    const Path& x = paths_[c.path[s]];
    const Path& y = paths_[c.path[(s + 1) % 3]];
    std::set<int> others;
    int boundary = 0, face = -1, total = 0;
    bool mixedFaces = false;
    int i = 0, j = 0;
    for (uint8_t step : c.order[s]) {
      Entity tri[3] = {x[i], y[j], step == 0 ? x[i + 1] : y[j + 1]};
      (step == 0 ? i : j)++;
      if (tri[2] == tri[0] || tri[2] == tri[1]) continue;  // flat at a shared top
      Entity f = mesh_.findEntity(Topo::Triangle, tri);
      ++total;
      auto up = mesh_.up(f);
      EntityId on = mesh_.classification(f);
      if (up.size() == 1 && on.dim == 2) {
        ++boundary;
        if (face >= 0 && face != on.tag) mixedFaces = true;
        face = on.tag;
        continue;
      }
      for (Entity t : up) {
        auto it = columnOfTet_.find(t);
        if (it == columnOfTet_.end()) others.insert(-1);
        else if (it->second != ci) others.insert(it->second);
      }
    }
    if (boundary == total && !mixedFaces) {
      c.type[s] = SideType::Boundary;
      c.boundaryFace[s] = face;
    } else if (boundary == 0 && others.size() == 1 && *others.begin() >= 0) {
      c.type[s] = SideType::Shared;
    } else {
      c.type[s] = SideType::Constrained;
    }
  }
}

void ColumnRefiner::reclassifyAll() {
  columnOfTet_.clear();
  for (size_t ci = 0; ci < columns_.size(); ++ci)
    if (!columns_[ci].keep)
      for (Entity t : columns_[ci].tets) columnOfTet_[t] = int(ci);
  for (size_t ci = 0; ci < columns_.size(); ++ci)
    if (!columns_[ci].keep) classifySides(int(ci));
}
}  // namespace galm::thin
