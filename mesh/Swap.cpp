// Edge swap (A.4). In a volume the ring of tets around the edge is replaced by the best
// triangulation of the ring polygon (dynamic programming over sub-polygons, maximising the
// worst tet quality); quality <= 0 means orient3d <= 0, so "best > 0" is the validity test.
#include <algorithm>
#include <limits>
#include <map>
#include <optional>

#include "common/Check.h"
#include "mesh/Modify.h"
#include "mesh/ModifyDetail.h"
#include "mesh/Quality.h"

namespace galm::mesh {

namespace {

using detail::Planned;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Position of v in a list, or -1.
int positionOf(const EntityList& list, Entity v) {
  for (int i = 0; i < list.size(); ++i)
    if (list[i] == v) return i;
  return -1;
}

// True if (x0, x1, x2) is a rotation of (y0, y1, y2).
bool sameCycle(const Entity* x, const Entity* y) {
  for (int r = 0; r < 3; ++r)
    if (x[0] == y[r] && x[1] == y[(r + 1) % 3] && x[2] == y[(r + 2) % 3]) return true;
  return false;
}

// True if triangle `face` is stored with the outward orientation of tet `tet`.
bool outwardOf(const Mesh& mesh, Entity face, Entity tet) {
  const EntityList tv = mesh.vertices(tet), fv = mesh.vertices(face);
  for (int i = 0; i < 4; ++i) {
    if (mesh.down(tet, i) != face) continue;
    auto local = downVerticesOf(Topo::Tet, i);
    Entity want[3] = {tv[local[0]], tv[local[1]], tv[local[2]]};
    Entity have[3] = {fv[0], fv[1], fv[2]};
    return sameCycle(want, have);
  }
  GALM_CHECK(false, "face is not a face of the tet");
  return false;
}

// Ordered pair (c, d) of the vertices of `tet` other than a and b such that (a, b, c, d) is
// an even permutation of the tet's canonical order, i.e. positively oriented.
std::pair<Entity, Entity> oppositePair(const Mesh& mesh, Entity tet, Entity a, Entity b) {
  const EntityList tv = mesh.vertices(tet);
  int perm[4] = {positionOf(tv, a), positionOf(tv, b), -1, -1};
  int k = 2;
  for (int i = 0; i < 4; ++i)
    if (i != perm[0] && i != perm[1]) perm[k++] = i;
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (perm[i] > perm[j]) ++inversions;
  Entity c = tv[perm[2]], d = tv[perm[3]];
  return inversions % 2 == 0 ? std::pair{c, d} : std::pair{d, c};
}

// One polygon to retriangulate: ring vertices in ring order, its closing edge (last, first)
// either an existing ring edge (closed ring) or the new boundary edge (open chain).
struct Polygon {
  std::vector<Entity> q;
  EntityId region;
  Entity firstTet;  // the tet on the polygon's first ring edge (open chains)
};

// Best triangulation of a polygon: tets (qi, qj, ql, b) and (qj, qi, ql, a) for i < j < l.
class PolygonTriangulator {
 public:
  PolygonTriangulator(const Mesh& mesh, const Polygon& poly, Entity a, Entity b,
                      const std::function<bool(Entity, Entity)>& allow)
      : mesh_(mesh), q_(poly.q), a_(a), b_(b), n_(int(poly.q.size())), allow_(allow),
        best_(n_ * n_, -kInf), choice_(n_ * n_, -1) {}

  // Fills the tables; returns the worst tet quality of the best triangulation.
  double solve() {
    for (int i = 0; i + 1 < n_; ++i) best_[i * n_ + i + 1] = kInf;
    for (int len = 2; len < n_; ++len) {
      for (int i = 0; i + len < n_; ++i) {
        const int l = i + len;
        if (!(i == 0 && l == n_ - 1) &&
            (mesh_.findEdge(q_[i], q_[l]).valid() || (allow_ && !allow_(q_[i], q_[l]))))
          continue;
        double& best = best_[i * n_ + l];
        for (int j = i + 1; j < l; ++j) {
          double q = std::min(best_[i * n_ + j], best_[j * n_ + l]);
          if (q <= best) continue;
          q = std::min(q, triangleQuality(i, j, l));
          if (q > best) {
            best = q;
            choice_[i * n_ + l] = j;
          }
        }
      }
    }
    return best_[n_ - 1];
  }

  // The triangles (i, j, l) of the solution.
  void triangles(int i, int l, std::vector<std::array<int, 3>>& out) const {
    if (l - i < 2) return;
    const int j = choice_[i * n_ + l];
    out.push_back({i, j, l});
    triangles(i, j, out);
    triangles(j, l, out);
  }

 private:
  double triangleQuality(int i, int j, int l) const {
    // A triangle whose three edges all exist may already be a face elsewhere.
    if (l - i == 2 || (i == 0 && l == n_ - 1 && (j == 1 || j == n_ - 2))) {
      Entity t[3] = {q_[i], q_[j], q_[l]};
      if (mesh_.findEntity(Topo::Triangle, t).valid()) return -kInf;
    }
    const Vec3 &pi = mesh_.point(q_[i]), &pj = mesh_.point(q_[j]), &pl = mesh_.point(q_[l]);
    return std::min(tetQuality(pi, pj, pl, mesh_.point(b_)),
                    tetQuality(pj, pi, pl, mesh_.point(a_)));
  }

  const Mesh& mesh_;
  const std::vector<Entity>& q_;
  Entity a_, b_;
  int n_;
  const std::function<bool(Entity, Entity)>& allow_;
  std::vector<double> best_;
  std::vector<int> choice_;
};

bool swapSurfaceEdge(Mesh& mesh, Entity edge, const ModifyOptions& options) {
  const EntityId on = mesh.classification(edge);
  const auto up = mesh.up(edge);
  if (on.dim != 2 || up.size() != 2) return false;
  const Entity t1 = up[0], t2 = up[1];
  if (t1.topo != Topo::Triangle || t2.topo != Topo::Triangle) return false;
  if (mesh.classification(t1) != on || mesh.classification(t2) != on) return false;
  // t1 = (a, b, c) with a -> b along t1; t2 must run b -> a (consistent orientation).
  const EntityList v1 = mesh.vertices(t1), v2 = mesh.vertices(t2);
  const Entity e0 = mesh.down(edge, 0), e1 = mesh.down(edge, 1);
  int p = positionOf(v1, e0);
  Entity a = e0, b = e1;
  if (v1[(p + 1) % 3] != e1) std::swap(a, b);
  const Entity c = v1[(positionOf(v1, b) + 1) % 3];
  const int pb = positionOf(v2, b);
  if (v2[(pb + 1) % 3] != a) return false;
  const Entity d = v2[(pb + 2) % 3];
  if (c == d || mesh.findEdge(c, d).valid()) return false;

  const detail::Positions pos(mesh, Entity{}, Vec3::Zero());
  const Vec3 n1 = detail::normalOf(std::span(v1.begin(), v1.end()), pos);
  const Vec3 n2 = detail::normalOf(std::span(v2.begin(), v2.end()), pos);
  const std::array<Entity, 3> new1{a, d, c}, new2{d, b, c};
  for (const auto& t : {new1, new2}) {
    const Vec3 n = detail::normalOf(t, pos);
    if (!detail::turnAcceptable(n1, n, options.maxNormalTurnDegrees) ||
        !detail::turnAcceptable(n2, n, options.maxNormalTurnDegrees))
      return false;
  }
  if (options.swapRequiresImprovement) {
    auto q = [&](Entity x, Entity y, Entity z) {
      return galm::mesh::triangleQuality(mesh.point(x), mesh.point(y), mesh.point(z));
    };
    if (std::min(q(a, d, c), q(d, b, c)) <= std::min(q(v1[0], v1[1], v1[2]), q(v2[0], v2[1], v2[2])))
      return false;
  }
  std::vector<Planned> plans;
  Planned e = detail::planOf(Topo::Edge, on, EntityList{});
  e.count = 2;
  e.verts[0] = c;
  e.verts[1] = d;
  plans.push_back(e);
  for (const auto& t : {new1, new2}) {
    Planned p3 = e;
    p3.topo = Topo::Triangle;
    p3.count = 3;
    std::copy(t.begin(), t.end(), p3.verts.begin());
    plans.push_back(p3);
  }
  detail::replaceCavity(mesh, {t1, t2, edge}, std::move(plans));
  return true;
}

// A plan entry of the given vertices, in canonical order.
Planned planned(Topo topo, EntityId on, std::initializer_list<Entity> vs) {
  Planned p;
  p.topo = topo;
  p.on = on;
  for (Entity v : vs) p.verts[size_t(p.count++)] = v;
  return p;
}

// The tets around an edge and its boundary faces (A.4's shell).
struct EdgeShell {
  Entity a, b;                  // the edge's vertices
  std::vector<Entity> tets;     // sorted
  std::vector<Entity> boundary; // its triangles on the model face (two, or none inside)
  // Ring vertex -> (its successor around the edge, the tet between them).
  std::map<Entity, std::pair<Entity, Entity>> next;
};

// The shell of `edge`, if it may be swapped: classified inside a region or on a face (A.4
// rule 1: never across a model edge or vertex), with only tets around it, and each ring
// vertex once.
std::optional<EdgeShell> shellOf(const Mesh& mesh, Entity edge) {
  const EntityId on = mesh.classification(edge);
  if (on.dim < 2) return std::nullopt;
  EdgeShell shell;
  shell.a = mesh.down(edge, 0), shell.b = mesh.down(edge, 1);
  for (Entity f : mesh.up(edge)) {
    if (f.topo != Topo::Triangle) return std::nullopt;
    const EntityId fon = mesh.classification(f);
    if (fon.dim == 2) {
      if (fon != on) return std::nullopt;
      shell.boundary.push_back(f);
    }
    for (Entity r : mesh.up(f)) {
      if (r.topo != Topo::Tet) return std::nullopt;
      shell.tets.push_back(r);
    }
  }
  std::sort(shell.tets.begin(), shell.tets.end());
  shell.tets.erase(std::unique(shell.tets.begin(), shell.tets.end()), shell.tets.end());
  if (shell.tets.empty()) return std::nullopt;
  if (on.dim == 3 ? !shell.boundary.empty() : shell.boundary.size() != 2) return std::nullopt;
  for (Entity t : shell.tets) {
    auto [c, d] = oppositePair(mesh, t, shell.a, shell.b);
    if (!shell.next.emplace(c, std::pair{d, t}).second) return std::nullopt;
  }
  return shell;
}

// The vertex of a boundary face of the shell that is not on the edge.
Entity ringVertex(const Mesh& mesh, const EdgeShell& shell, Entity face) {
  for (Entity v : mesh.vertices(face))
    if (v != shell.a && v != shell.b) return v;
  return Entity{};
}

// The polygons to retriangulate: inside a region one closed ring through every tet; on a
// face, the boundary faces cut the ring into one chain (a 2-manifold face) or two (an
// interface or embedded face), each between the two ring vertices on the face. Empty if
// the ring does not close as it must, or the new boundary edge may not be made.
std::vector<Polygon> ringPolygons(const Mesh& mesh, Entity edge, const EdgeShell& shell,
                                  const ModifyOptions& options) {
  const EntityId on = mesh.classification(edge);
  const size_t n = shell.tets.size();
  std::vector<Polygon> polygons;
  if (on.dim == 3) {
    Polygon poly;
    Entity start = shell.next.begin()->first, v = start;
    do {
      auto it = shell.next.find(v);
      if (it == shell.next.end()) return {};
      poly.q.push_back(v);
      v = it->second.first;
    } while (v != start && poly.q.size() <= n);
    if (v != start || poly.q.size() != n || mesh.up(edge).size() != n) return {};
    poly.region = on;
    polygons.push_back(std::move(poly));
    return polygons;
  }
  const Entity s = ringVertex(mesh, shell, shell.boundary[0]);
  const Entity t = ringVertex(mesh, shell, shell.boundary[1]);
  size_t covered = 0;
  for (Entity start : {s, t}) {
    auto it = shell.next.find(start);
    if (it == shell.next.end()) continue;
    Polygon poly;
    poly.firstTet = it->second.second;
    poly.region = mesh.classification(poly.firstTet);
    Entity v = start;
    poly.q.push_back(v);
    do {
      auto step = shell.next.find(v);
      if (step == shell.next.end()) return {};
      if (mesh.classification(step->second.second) != poly.region) return {};
      v = step->second.first;
      poly.q.push_back(v);
    } while (v != s && v != t && poly.q.size() <= n + 1);
    if (v == start || poly.q.size() < 3) return {};  // a one-tet chain is not swapped
    covered += poly.q.size() - 1;
    polygons.push_back(std::move(poly));
  }
  if (polygons.empty() || covered != n) return {};
  if (mesh.findEdge(s, t).valid()) return {};
  if (options.allowNewEdge && !options.allowNewEdge(s, t)) return {};
  return polygons;
}

// Worst tet quality of a list of tets.
double worstQuality(const Mesh& mesh, const std::vector<Entity>& tets) {
  double worst = kInf;
  for (Entity r : tets) {
    const EntityList v = mesh.vertices(r);
    worst = std::min(worst, tetQuality(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]),
                                       mesh.point(v[3])));
  }
  return worst;
}

// On a face: the new boundary edge (p0, pk) and its two triangles, oriented as the old
// ones were with respect to the first chain's tets (there the tets on the closing edge
// are (p0, pj, pk, b) and (pj, p0, pk, a), whose outward faces are (pk, p0, b) and
// (p0, pk, a)). False if a new triangle turns too far from the old ones (A.4 rule 2).
bool planBoundaryTriangles(const Mesh& mesh, EntityId on, const EdgeShell& shell,
                           const Polygon& first, const ModifyOptions& options,
                           std::vector<Planned>& plans) {
  const Entity p0 = first.q.front(), pk = first.q.back(), a = shell.a, b = shell.b;
  const Entity oldFace = ringVertex(mesh, shell, shell.boundary[0]) == p0 ? shell.boundary[0]
                                                                         : shell.boundary[1];
  const bool outward = outwardOf(mesh, oldFace, first.firstTet);
  const size_t begin = plans.size();
  plans.push_back(planned(Topo::Edge, on, {p0, pk}));
  if (outward) {
    plans.push_back(planned(Topo::Triangle, on, {pk, p0, b}));
    plans.push_back(planned(Topo::Triangle, on, {p0, pk, a}));
  } else {
    plans.push_back(planned(Topo::Triangle, on, {p0, pk, b}));
    plans.push_back(planned(Topo::Triangle, on, {pk, p0, a}));
  }
  const detail::Positions pos(mesh, Entity{}, Vec3::Zero());
  for (size_t i = begin + 1; i <= begin + 2; ++i) {
    const Vec3 n = detail::normalOf(plans[i].vertices(), pos);
    for (Entity f : shell.boundary) {
      const EntityList fv = mesh.vertices(f);
      if (!detail::turnAcceptable(detail::normalOf(std::span(fv.begin(), fv.end()), pos), n,
                                  options.maxNormalTurnDegrees))
        return false;
    }
  }
  return true;
}

// A.4 in a volume: the shell of the edge, its ring polygons, the best triangulation of
// each (valid, and better than the old tets where asked), the new boundary triangles on a
// face, then the cavity replaced.
bool swapVolumeEdge(Mesh& mesh, Entity edge, const ModifyOptions& options) {
  const std::optional<EdgeShell> shell = shellOf(mesh, edge);
  if (!shell) return false;
  const std::vector<Polygon> polygons = ringPolygons(mesh, edge, *shell, options);
  if (polygons.empty()) return false;

  double newWorst = kInf;
  std::vector<std::vector<std::array<int, 3>>> solutions;
  for (const Polygon& poly : polygons) {
    PolygonTriangulator tri(mesh, poly, shell->a, shell->b, options.allowNewEdge);
    newWorst = std::min(newWorst, tri.solve());
    if (!(newWorst > 0.0)) return false;
    solutions.emplace_back();
    tri.triangles(0, int(poly.q.size()) - 1, solutions.back());
  }
  if (options.swapRequiresImprovement && !(newWorst > worstQuality(mesh, shell->tets))) return false;

  std::vector<Planned> plans;
  const EntityId on = mesh.classification(edge);
  if (on.dim == 2 && !planBoundaryTriangles(mesh, on, *shell, polygons[0], options, plans))
    return false;
  for (size_t k = 0; k < polygons.size(); ++k) {
    const auto& q = polygons[k].q;
    for (const auto& [i, j, l] : solutions[k]) {
      plans.push_back(planned(Topo::Tet, polygons[k].region, {q[i], q[j], q[l], shell->b}));
      plans.push_back(planned(Topo::Tet, polygons[k].region, {q[j], q[i], q[l], shell->a}));
    }
  }
  std::vector<Entity> doomed = shell->tets;
  for (Entity f : mesh.up(edge)) doomed.push_back(f);
  doomed.push_back(edge);
  detail::replaceCavity(mesh, std::move(doomed), std::move(plans));
  return true;
}

}  // namespace

bool swapEdge(Mesh& mesh, Entity edge, const ModifyOptions& options) {
  GALM_CHECK(edge.topo == Topo::Edge && mesh.alive(edge), "swapEdge needs a live edge");
  bool hasRegions = false;
  for (Entity f : mesh.up(edge)) hasRegions = hasRegions || !mesh.up(f).empty();
  return hasRegions ? swapVolumeEdge(mesh, edge, options) : swapSurfaceEdge(mesh, edge, options);
}

}  // namespace galm::mesh
