// Splitting of deficient paths and the rebuild of columns as stacked wedges (thesis 12.1,
// 12.3 and 12.3.2). The plan is made on the combinatorial level first (which columns,
// which diagonals); the mesh is changed only for columns whose new tets are all valid.

#include "thin/StackedWedges.h"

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
#include "thin/ModelGeometry.h"
#include "thin/PathSet.h"
#include "thin/ThinTopology.h"
#include "thin/Waves.h"
#include "thin/WedgeSweep.h"

namespace galm::thin {
namespace {

using mesh::Entity;
using mesh::Mesh;
using mesh::Topo;

// Point and parameters on the model entity `on` closest to x (x itself in a region).
std::pair<Vec3, Vec2> onEntity(const model::Model& model, EntityId on, const Vec3& x) {
  if (on.dim == 2) {
    model::ClosestPoint c = model.closestPointOnFace(on.tag, x);
    return {c.point, c.param};
  }
  if (on.dim == 1) {
    model::ClosestPoint c = model.closestPointOnEdge(on.tag, x);
    return {c.point, c.param};
  }
  return {x, Vec2::Zero()};
}

struct Column {
  std::array<int, 3> path{};        // path ids for a, b, c (base first)
  std::vector<Entity> tets;         // current tets of the column
  EntityId region;
  std::array<SideType, 3> type{};   // sides ab, bc, ca
  std::array<std::vector<int>, 3> quad;  // per side, per level: quad id
  std::array<SideOrder, 3> order;   // current triangulation of each side
  std::array<int, 3> boundaryFace{-1, -1, -1};
  bool keep = false;                // left as split
  int sharedTops = 0;               // paths ending at another path's end (12.2.2): 0, 1, 2
  bool dropped = false;             // the same volume as other columns: ignored
  const char* why = nullptr;        // why it was left as it is
  // A column on a wave (see routeWaves): its entry side is fixed (by the mesh around, or
  // by the previous column of the wave), its exit side takes what the sweep gives.
  int wave = -1, entry = -1, exit = -1, next = -1;
  // Split at the centroids of its base and top (Fig. 12.12b): its sides are taken as they
  // come (fixed, or from the plan); `z` is the new path, made when the column is planned.
  bool split = false;
  Path z;
};

// One sub-quad (a level of a lateral side), shared by up to two wedges, with its diagonal.
// Keyed by its corners, so that columns that see it from opposite walls (at levels k and
// N - 1 - k) share one variable.
struct Quad {
  std::vector<std::pair<int, int>> wedges;  // (column, level)
  bool diagThroughMin = true;  // the diagonal through the smallest vertex id of the four
  bool fixed = false;          // constrained by the mesh around
  bool boundary = false;       // on a free boundary strip of a model face
};

class Refiner {
 public:
  Refiner(Mesh& mesh, const model::Model& model, const OppositeSearch& search,
          const StackOptions& options)
      : mesh_(mesh), model_(model), search_(search), n_(options.through),
        levels_(pathLevels(options.through, options.wallRatio)) {}

  StackResult run() {
    findCandidates();
    collectColumns(false);
    routeWaves();
    reposition();
    splitPaths();
    collectColumns(true);
    plan();
    rebuild();
    for (const Column& c : columns_)
      if (c.keep && !c.dropped && c.why)
        for (int id : c.path) result_.columnReason[paths_[id].front().index] = c.why;
    return result_;
  }

 private:
  // ---- candidates (the opposite face exists) --------------------------------------
  void findCandidates() {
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

  int pathFor(int entry) {
    auto it = pathOfEntry_.find(entry);
    if (it != pathOfEntry_.end()) return it->second;
    int id = paths_.add(search_.vertices[entry].path);
    pathOfEntry_[entry] = id;
    return id;
  }

  // ---- 13.1.1: node repositioning ---------------------------------------------------
  // The opposite vertex moves as close as it can on its model entity to the reference
  // vertex (A.6, with bisection back towards where it was); where it cannot, the reference
  // vertex moves towards the opposite one. Then the path's inner vertices (in the region)
  // move onto the line between them. An opposite vertex shared by several paths stays.
  void reposition() {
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

  // Moves vertex x to the point of its model entity closest to `to`; true if it moved.
  bool moveTowards(Entity x, const Vec3& to, const ModelGeometry& geometry) {
    EntityId on = mesh_.classification(x);
    if (on.dim == 0 || on.dim == 3) return false;
    model::ClosestPoint c = on.dim == 2 ? model_.closestPointOnFace(on.tag, to, mesh_.param(x))
                                        : model_.closestPointOnEdge(on.tag, to);
    if ((c.point - mesh_.point(x)).norm() < 1e-12) return true;
    return mesh::repositionVertex(mesh_, x, c.point, c.param, &geometry);
  }

  // ---- 12.1: split the longest edge of each short path until it has N edges ---------
  void splitPaths() {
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
        auto [x, param] = onEntity(model_, mesh_.classification(edge),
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

  // ---- columns after the splits -----------------------------------------------------
  // Finds each column's tets and side triangulations on the current mesh. Before the
  // splits (`split` false) paths may have any number of edges up to N; after, exactly N.
  void collectColumns(bool split) {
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

  // Waves (Waves.h) from the columns next to tets that stay. Only then are paths split.
  void routeWaves() {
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

  // True if side t of column a and side s of column b join the same two paths.
  bool sameSide(const Column& a, int t, const Column& b, int s) const {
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
  // The other column on (shared) side s of column ci and its side facing ci, or {-1, -1}.
  std::pair<int, int> across(int ci, int s) const {
    const Column& c = columns_[ci];
    for (Entity t0 : tetsAround(mesh_, paths_[c.path[s]].front()))
      if (auto it = columnOfTet_.find(t0); it != columnOfTet_.end() && it->second != ci) {
        const Column& o = columns_[it->second];
        for (int t = 0; t < 3; ++t)
          if (sameSide(o, t, c, s)) return {it->second, t};
      }
    return {-1, -1};
  }

  // The column's tets fill a stack of wedges: 3N tets, every lateral face in a strip.
  bool wedgeStructure(Column& c) {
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

  void classifySides(int ci) {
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

  // ---- the plan: one diagonal per sub-quad, no cyclic wedge --------------------------
  // Corners of sub-quad `level` of side s of column c: (x_k, x_k+1, y_k, y_k+1).
  std::array<Entity, 4> corners(const Column& c, int s, int level) const {
    const Path& x = paths_[c.path[s]];
    const Path& y = paths_[c.path[(s + 1) % 3]];
    return {x[level], x[level + 1], y[level], y[level + 1]};
  }
  // True if the diagonal of the sub-quad makes path x step first ((x_k+1, y_k)).
  static bool xFirst(const std::array<Entity, 4>& q, bool diagThroughMin) {
    Entity m = std::min({q[0], q[1], q[2], q[3]});
    bool minOnXFirstDiag = m == q[1] || m == q[2];
    return diagThroughMin == minOnXFirstDiag;
  }
  static bool diagThroughMinFor(const std::array<Entity, 4>& q, bool xFirstWanted) {
    Entity m = std::min({q[0], q[1], q[2], q[3]});
    bool minOnXFirstDiag = m == q[1] || m == q[2];
    return xFirstWanted == minOnXFirstDiag;
  }

  int quadOf(const Column& c, int s, int k) const {
    GALM_CHECK(k < int(c.quad[s].size()) && c.quad[s][k] < int(quads_.size()),
               "thin: a column's quads were not registered");
    return c.quad[s][k];
  }

  void registerQuads() {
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

  void plan() {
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

  // Marks column ci to be split at its centroids (Fig. 12.12b); false if it cannot be (its
  // top is an edge or a vertex: 12.2.2) or if that would not help: a fixed side that is
  // not already a zigzag of N levels is a fan once its paths are split, with an edge
  // straight across the thickness, so the column would stay deficient with new vertices.
  bool markSplit(int ci) {
    Column& c = columns_[ci];
    if (c.sharedTops != 0 || c.wave >= 0) return false;
    for (int s = 0; s < 3; ++s)
      if (c.type[s] == SideType::Constrained &&
          (int(c.order[s].size()) != 2 * n_ || kindOf(c.order[s]) != SideKind::Zigzag))
        return false;
    c.split = true;
    return true;
  }

  // Leaves column ci as it is, says why, and counts it.
  void leave(int ci, const char* why, int& counter) {
    columns_[ci].keep = true;
    columns_[ci].why = why;
    ++counter;
  }

  // Columns kept as split become the mesh around their neighbours.
  void reclassifyAll() {
    columnOfTet_.clear();
    for (size_t ci = 0; ci < columns_.size(); ++ci)
      if (!columns_[ci].keep)
        for (Entity t : columns_[ci].tets) columnOfTet_[t] = int(ci);
    for (size_t ci = 0; ci < columns_.size(); ++ci)
      if (!columns_[ci].keep) classifySides(int(ci));
  }

  // ---- the rebuild -------------------------------------------------------------------
  struct Plan {
    std::set<std::array<Entity, 3>> exitStrip;  // a wave column's exit side (sorted triples)
    std::vector<std::array<Entity, 4>> tets;  // positively ordered
    std::vector<std::pair<int, std::array<Entity, 3>>> boundaryTris;  // model face, vertices
    std::vector<Entity> replacedFaces;  // a split column's base and top triangles
  };

  // The zigzag a free side gets from its quads' diagonals.
  SideOrder zigzagOf(const Column& c, int s) const {
    std::vector<bool> xf(n_);
    for (int k = 0; k < n_; ++k)
      xf[k] = xFirst(corners(c, s, k), quads_[quadOf(c, s, k)].diagThroughMin);
    return zigzagSide(xf);
  }

  // The order of side s of column c that the triangles `strip` (sorted vertex triples)
  // make, or nullopt if they do not make one.
  std::optional<SideOrder> orderFromStrip(const Column& c, int s,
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

  // The sweep of a wave column: its entry side (fixed) and its third side (fixed by the
  // mesh around, else a zigzag) merged through their common path; the exit side is what
  // results. Each segment between two steps of the common path takes the entry side's
  // steps and the third side's steps alternately.
  std::optional<std::array<SideOrder, 3>> waveSides(const Column& c, const SideOrder& entry) const {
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

  std::optional<Plan> planColumn(const Column& c,
                                 const std::optional<std::array<SideOrder, 3>>& given = std::nullopt) {
    std::array<SideOrder, 3> sides;
    if (given) sides = *given;
    else
      for (int s = 0; s < 3; ++s) sides[s] = zigzagOf(c, s);
    std::optional<std::vector<int>> sweep = sweepOrder(sides[0], sides[1], sides[2], {n_, n_, n_});
    if (!sweep) return std::nullopt;
    const Path* p[3] = {&paths_[c.path[0]], &paths_[c.path[1]], &paths_[c.path[2]]};
    Plan plan;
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

  // A split column (Fig. 12.12b): the centroid path z from the base's centroid to the
  // top's, and three columns (P_i, P_i+1, z) whose new sides centroidSplitSides chooses.
  std::optional<Plan> planSplit(int ci) {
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
      auto [z0, uv0] = onEntity(model_, onBase, centroid(base));
      auto [zn, uvn] = onEntity(model_, onTop, centroid(top));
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
    Plan plan;
    for (int i = 0; i < 3; ++i) {
      Column sub;
      sub.path = {c.path[i], c.path[(i + 1) % 3], zPath_[ci]};
      sub.type = {c.type[i], SideType::Shared, SideType::Shared};
      sub.boundaryFace = {c.boundaryFace[i], -1, -1};
      sub.tets = c.tets;  // for worstAllowed
      sub.region = c.region;
      std::optional<Plan> part = planColumn(sub, sides->sides[i]);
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

  double worstAllowed(const Column& c) const {
    double worst = 170.0;
    for (Entity t : c.tets) {
      mesh::EntityList v = mesh_.vertices(t);
      worst = std::max(worst, mesh::tetMaxDihedralAngle(mesh_.point(v[0]), mesh_.point(v[1]),
                                                        mesh_.point(v[2]), mesh_.point(v[3])));
    }
    return worst;
  }

  Vec3 target(Entity v) const {
    auto it = targets_.find(v);
    return it == targets_.end() ? mesh_.point(v) : it->second.first;
  }

  // Equidistributed (or clustered) positions along the line between the ends (13.2).
  void computeTargets() {
    targets_.clear();
    for (const Column& c : columns_) {
      if (c.keep) continue;
      for (int id : c.path) {
        const Path& p = paths_[id];
        const Vec3 a = mesh_.point(p.front()), b = mesh_.point(p.back());
        for (int k = 1; k < n_; ++k) {
          if (targets_.count(p[k])) continue;
          targets_[p[k]] = onEntity(model_, mesh_.classification(p[k]), a + levels_[k] * (b - a));
        }
      }
    }
  }

  void rebuild() {
    for (int round = 0; round < 20; ++round) {
      computeTargets();
      std::vector<std::pair<int, Plan>> plans;
      std::set<Entity> planned;
      bool dropped = false;
      for (size_t ci = 0; ci < columns_.size(); ++ci) {
        if (columns_[ci].keep || columns_[ci].wave >= 0) continue;
        std::optional<Plan> plan =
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
        std::vector<std::pair<int, Plan>> wavePlans;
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
          std::optional<Plan> plan = sides ? planColumn(c, sides) : std::nullopt;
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

  void commit(const std::vector<std::pair<int, Plan>>& plans) {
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

  bool isLateralBoundary(Entity f, const std::vector<std::pair<int, Plan>>& plans) {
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

  bool isPathEdge(Entity e) {
    if (pathEdges_.empty())
      for (const Column& c : columns_)
        for (int id : c.path)
          for (size_t i = 0; i + 1 < paths_[id].size(); ++i)
            pathEdges_.insert(mesh_.findEdge(paths_[id][i], paths_[id][i + 1]));
    return pathEdges_.count(e) > 0;
  }

  Mesh& mesh_;
  const model::Model& model_;
  const OppositeSearch& search_;
  int n_;
  std::vector<double> levels_;
  PathSet paths_;
  std::map<int, int> pathOfEntry_;
  std::vector<Column> columns_;
  std::vector<Quad> quads_;
  std::map<Entity, int> columnOfTet_;
  std::map<int, int> zPath_;  // split column -> its centroid path's id
  std::map<Entity, std::pair<Vec3, Vec2>> targets_;
  std::set<Entity> lateralFaces_, pathEdges_;
  StackResult result_;
};

}  // namespace

std::vector<double> pathLevels(int n, double wallRatio) {
  // Heights grow geometrically from each wall to the middle with ratio r per element, so
  // that the middle element is wallRatio times the wall element.
  std::vector<double> h(n, 1.0);
  int half = n / 2;
  double r = half > 0 && wallRatio > 0 ? std::pow(wallRatio, 1.0 / std::max(1, (n - 1) / 2)) : 1;
  for (int i = 0; i < n; ++i) {
    int fromWall = std::min(i, n - 1 - i);
    h[i] = std::pow(r, fromWall);
  }
  std::vector<double> s(n + 1, 0.0);
  for (int i = 0; i < n; ++i) s[i + 1] = s[i] + h[i];
  for (double& x : s) x /= s[n];
  return s;
}

StackResult refineThroughThickness(Mesh& mesh, const model::Model& model,
                                   const OppositeSearch& search, const StackOptions& options) {
  return Refiner(mesh, model, search, options).run();
}

}  // namespace galm::thin
