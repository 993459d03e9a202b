#include "volume/SliverRemoval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::volume {

using mesh::Entity;
using mesh::Topo;

double tetDihedralQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                          double obtuseWeight) {
  if (orient3d(a, b, c, d) <= 0.0) return -1.0;
  // sin(angle at edge ij) = 6V |ij| / (4 A_k A_l), A_k: area of the face opposite k; the
  // angle is obtuse where the outward normals of those faces point the same way.
  const Vec3 p[4] = {a, b, c, d};
  const double sixV = std::abs((b - a).dot((c - a).cross(d - a)));
  Vec3 normal[4];
  double area[4];
  for (int k = 0; k < 4; ++k) {
    const Vec3 &x = p[(k + 1) % 4], &y = p[(k + 2) % 4], &z = p[(k + 3) % 4];
    normal[k] = (y - x).cross(z - x);
    if (normal[k].dot(p[k] - x) > 0) normal[k] = -normal[k];
    area[k] = 0.5 * normal[k].norm();
  }
  double worst = 1.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      int k = 0;
      while (k == i || k == j) ++k;
      const int l = 6 - i - j - k;
      const double den = 4.0 * area[k] * area[l];
      if (den <= 0.0) return 0.0;
      double sine = sixV * (p[j] - p[i]).norm() / den;
      if (normal[k].dot(normal[l]) > 0) sine *= obtuseWeight;
      worst = std::min(worst, sine);
    }
  return worst;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Reconnection {
  std::vector<Entity> old;                  // tets replaced
  std::vector<std::array<Entity, 4>> made;  // positively oriented new tets
  double before = kInf, after = -kInf;      // smallest dihedral sine of old and new tets
};

class Improver {
 public:
  Improver(mesh::Mesh& m, const SliverOptions& o) : m_(m), o_(o) {}

  double quality(Entity t) const {
    auto v = m_.vertices(t);
    return tetDihedralQuality(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]),
                              o_.obtuseWeight);
  }
  double quality(const std::array<Entity, 4>& v) const {
    return tetDihedralQuality(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]),
                              o_.obtuseWeight);
  }

  bool bad(Entity t) const {
    if (t.topo != Topo::Tet || (o_.isFixed && o_.isFixed(t))) return false;
    auto v = m_.vertices(t);
    const mesh::DihedralRange a = mesh::tetDihedralRange(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]));
    return a.minDeg < o_.maxDihedralToFixDeg || (o_.minLargeDihedralToFixDeg > 0 && a.maxDeg > o_.minLargeDihedralToFixDeg);
  }

  std::vector<Entity> badTets() const {
    std::vector<Entity> out;
    for (Entity t : m_.entities(3))
      if (bad(t)) out.push_back(t);
    return out;
  }

  bool free(Entity t) const { return t.topo == Topo::Tet && !(o_.isFixed && o_.isFixed(t)); }

  // Edge removal: the ring q0..q(n-1) of interior edge (a, b), counter-clockwise seen from
  // b, is triangulated (Klincsek's dynamic programme) maximising the worst new tet; each
  // triangle (qi, qj, qk) makes tets (qi, qj, qk, b) and (qi, qk, qj, a).
  bool planEdgeRemoval(Entity edge, Reconnection& r) const {
    if (m_.classification(edge).dim != 3) return false;
    const Entity a = m_.down(edge, 0), b = m_.down(edge, 1);
    std::vector<Entity> tets;
    for (Entity f : m_.up(edge)) {
      if (f.topo != Topo::Triangle || m_.classification(f).dim != 3) return false;
      for (Entity t : m_.up(f))
        if (std::find(tets.begin(), tets.end(), t) == tets.end()) tets.push_back(t);
    }
    const int n = int(tets.size());
    if (n < 3 || n > kMaxRing) return false;
    std::vector<std::array<Entity, 2>> pairs;
    for (Entity t : tets) {
      if (!free(t)) return false;
      std::array<Entity, 2> cd;
      int k = 0;
      for (Entity v : m_.vertices(t))
        if (v != a && v != b) cd[k++] = v;
      if (orient3d(m_.point(a), m_.point(b), m_.point(cd[0]), m_.point(cd[1])) < 0)
        std::swap(cd[0], cd[1]);
      pairs.push_back(cd);
    }
    std::vector<Entity> q{pairs[0][0]};
    for (int i = 1; i < n; ++i) {
      auto it = std::find_if(pairs.begin(), pairs.end(),
                             [&](const auto& p) { return p[0] == q.back(); });
      if (it == pairs.end()) return false;
      q.push_back((*it)[1]);
    }
    {
      auto it = std::find_if(pairs.begin(), pairs.end(),
                             [&](const auto& p) { return p[0] == q.back(); });
      if (it == pairs.end() || (*it)[1] != q[0]) return false;
    }
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (q[i] == q[j]) return false;
    // Diagonals that are edges elsewhere would make a non-manifold mesh.
    std::vector<char> diagonalExists(n * n, 0);
    for (int i = 0; i < n; ++i)
      for (int k = i + 2; k < n; ++k)
        if (!(i == 0 && k == n - 1)) diagonalExists[i * n + k] = m_.findEdge(q[i], q[k]).valid();
    auto triQuality = [&](int i, int j, int k) {
      if (diagonalExists[i * n + j] || diagonalExists[j * n + k] || diagonalExists[i * n + k])
        return -kInf;
      if (n == 3) {
        const Entity tri[3] = {q[0], q[1], q[2]};
        if (m_.findEntity(Topo::Triangle, tri).valid()) return -kInf;
      }
      return std::min(quality({q[i], q[j], q[k], b}), quality({q[i], q[k], q[j], a}));
    };
    std::vector<double> best(n * n, kInf);
    std::vector<int> choice(n * n, -1);
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int k = i + len;
        double bk = -kInf;
        for (int j = i + 1; j < k; ++j) {
          const double v = std::min({best[i * n + j], best[j * n + k], triQuality(i, j, k)});
          if (v > bk) bk = v, choice[i * n + k] = j;
        }
        best[i * n + k] = bk;
      }
    r = Reconnection{};
    r.after = best[n - 1];
    if (!(r.after > 0)) return false;
    r.old = tets;
    for (Entity t : tets) r.before = std::min(r.before, quality(t));
    std::vector<std::array<int, 2>> stack{{0, n - 1}};
    while (!stack.empty()) {
      auto [i, k] = stack.back();
      stack.pop_back();
      if (k - i < 2) continue;
      const int j = choice[i * n + k];
      r.made.push_back({q[i], q[j], q[k], b});
      r.made.push_back({q[i], q[k], q[j], a});
      stack.push_back({i, j});
      stack.push_back({j, k});
    }
    return true;
  }

  // Face removal (2 -> 3): interior face (a, b, c) between tets with apexes p and q becomes
  // three tets around the new edge pq.
  bool planFaceRemoval(Entity face, Reconnection& r) const {
    if (m_.classification(face).dim != 3 || m_.up(face).size() != 2) return false;
    const Entity t0 = m_.up(face)[0], t1 = m_.up(face)[1];
    if (!free(t0) || !free(t1)) return false;
    auto fv = m_.vertices(face);
    std::array<Entity, 3> abc{fv[0], fv[1], fv[2]};
    auto apex = [&](Entity t) {
      for (Entity v : m_.vertices(t))
        if (v != abc[0] && v != abc[1] && v != abc[2]) return v;
      return Entity{};
    };
    Entity p = apex(t0), q = apex(t1);
    if (!p.valid() || !q.valid() || m_.findEdge(p, q).valid()) return false;
    if (orient3d(m_.point(abc[0]), m_.point(abc[1]), m_.point(abc[2]), m_.point(p)) < 0)
      std::swap(abc[1], abc[2]);
    // abc is counter-clockwise seen from p: the ring of edge (q, p).
    r = Reconnection{};
    r.old = {t0, t1};
    r.before = std::min(quality(t0), quality(t1));
    r.after = kInf;
    for (int i = 0; i < 3; ++i) {
      r.made.push_back({q, p, abc[i], abc[(i + 1) % 3]});
      r.after = std::min(r.after, quality(r.made.back()));
    }
    return r.after > 0;
  }

  void apply(const Reconnection& r) {
    const EntityId on = m_.classification(r.old[0]);
    mesh::removeCavity(m_, r.old);
    for (const auto& t : r.made) m_.buildEntity(Topo::Tet, on, t);
  }

  // The best reconnection around tet t that improves its neighbourhood; false if none.
  bool improve(Entity t) {
    Reconnection best, cand;
    bool found = false;
    auto consider = [&](bool planned) {
      if (!planned || !(cand.after > cand.before * (1.0 + 1e-9))) return;
      // All replaced tets are in one region (interior faces and edges only).
      for (Entity x : cand.old)
        if (m_.classification(x) != m_.classification(cand.old[0])) return;
      if (!found || cand.after - cand.before > best.after - best.before) best = cand, found = true;
    };
    for (Entity f : m_.downs(t)) consider(planFaceRemoval(f, cand));
    std::array<Entity, 6> edges;
    int ne = 0;
    for (Entity f : m_.downs(t))
      for (Entity e : m_.downs(f))
        if (std::find(edges.begin(), edges.begin() + ne, e) == edges.begin() + ne) edges[ne++] = e;
    for (int i = 0; i < ne; ++i) consider(planEdgeRemoval(edges[i], cand));
    if (found) apply(best);
    return found;
  }

 private:
  static constexpr int kMaxRing = 16;
  mesh::Mesh& m_;
  const SliverOptions& o_;
};

}  // namespace

SliverStats removeSlivers(mesh::Mesh& m, const SliverOptions& options) {
  SliverStats stats;
  if (options.maxDihedralToFixDeg <= 0 && options.minLargeDihedralToFixDeg <= 0) return stats;
  Improver improver(m, options);
  std::vector<Entity> bad = improver.badTets();
  stats.slivers = int(bad.size());
  for (int pass = 0; pass < options.passes && !bad.empty(); ++pass) {
    int made = 0;
    for (Entity t : bad) {
      // An earlier change may have deleted this tet (or reused its slot for a good one).
      if (!m.alive(t) || !improver.bad(t)) continue;
      made += improver.improve(t);
    }
    stats.swaps += made;
    bad = improver.badTets();
    if (made == 0) break;
  }
  stats.left = int(bad.size());
  return stats;
}

}  // namespace galm::volume
