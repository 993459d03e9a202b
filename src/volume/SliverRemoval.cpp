#include "volume/SliverRemoval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"

namespace galm::volume {

using mesh::Entity;
using mesh::Topo;

double tetDihedralQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                          double obtuseWeight, double above) {
  if (orient3d(a, b, c, d) <= 0.0) return -1.0;
  // sin(angle at edge ij) = 6V |ij| / (|n_k| |n_l|), n_k: the normal of the face opposite k
  // by a cross product (twice its area); the angle is obtuse where the outward normals of
  // those faces point the same way. Compared squared, so that one square root is taken, not
  // ten (this is the reconnections' and the vertex searches' inner loop).
  const Vec3 p[4] = {a, b, c, d};
  const double sixV = std::abs((b - a).dot((c - a).cross(d - a)));
  Vec3 normal[4];
  double normSq[4];
  for (int k = 0; k < 4; ++k) {
    const Vec3 &x = p[(k + 1) % 4], &y = p[(k + 2) % 4], &z = p[(k + 3) % 4];
    normal[k] = (y - x).cross(z - x);
    if (normal[k].dot(p[k] - x) > 0) normal[k] = -normal[k];
    normSq[k] = normal[k].squaredNorm();
  }
  const double weightSq = obtuseWeight * obtuseWeight;
  // An angle whose sine is at most `above` decides that the quality is too (the square
  // compared first; the root confirms, so that the early answer is exact).
  const double aboveSq = above > 0 ? above * above : -1.0;
  double worstSq = 1.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      int k = 0;
      while (k == i || k == j) ++k;
      const int l = 6 - i - j - k;
      const double den = normSq[k] * normSq[l];
      if (den <= 0.0) return 0.0;
      double sineSq = sixV * sixV * (p[j] - p[i]).squaredNorm() / den;
      if (normal[k].dot(normal[l]) > 0) sineSq *= weightSq;
      worstSq = std::min(worstSq, sineSq);
      if (worstSq <= aboveSq && std::sqrt(worstSq) <= above) return 0.0;
    }
  return std::sqrt(worstSq);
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
  double quality(const std::array<Entity, 4>& v, double above = -kInf) const {
    return tetDihedralQuality(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]),
                              o_.obtuseWeight, above);
  }

  bool bad(Entity t) const {
    if (t.topo != Topo::Tet || (o_.isFixed && o_.isFixed(t))) return false;
    auto v = m_.vertices(t);
    const mesh::DihedralRange a = mesh::tetDihedralRange(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]));
    return a.minDeg < o_.maxDihedralToFixDeg || (o_.minLargeDihedralToFixDeg > 0 && a.maxDeg > o_.minLargeDihedralToFixDeg);
  }

  /// The bad ones of sorted tets `among`, in their order.
  std::vector<Entity> badAmong(const std::vector<Entity>& among) const {
    std::vector<Entity> out;
    for (Entity t : among)
      if (m_.alive(t) && bad(t)) out.push_back(t);
    return out;
  }

  std::vector<Entity> badTets() const {
    std::vector<Entity> out;
    for (Entity t : m_.entities(3))
      if (bad(t)) out.push_back(t);
    return out;
  }

  bool free(Entity t) const { return t.topo == Topo::Tet && !(o_.isFixed && o_.isFixed(t)); }

  /// quality(t), remembered for the rest of one improve() (its plans share most tets).
  double cachedQuality(Entity t) const {
    for (const auto& [u, value] : qualities_)
      if (u == t) return value;
    qualities_.emplace_back(t, quality(t));
    return qualities_.back().second;
  }

  // Edge removal: the ring q0..q(n-1) of interior edge (a, b), counter-clockwise seen from
  // b, is triangulated (Klincsek's dynamic programme) maximising the worst new tet; each
  // triangle (qi, qj, qk) makes tets (qi, qj, qk, b) and (qi, qk, qj, a).
  bool planEdgeRemoval(Entity edge, Reconnection& r) const {
    if (m_.classification(edge).dim != 3) return false;
    const Entity a = m_.down(edge, 0), b = m_.down(edge, 1);
    // Fixed-size arrays: this runs some ten times per bad tet, and heap vectors were most
    // of its cost.
    std::array<Entity, kMaxRing> tets;
    int n = 0;
    for (Entity f : m_.up(edge)) {
      if (f.topo != Topo::Triangle || m_.classification(f).dim != 3) return false;
      for (Entity t : m_.up(f))
        if (std::find(tets.begin(), tets.begin() + n, t) == tets.begin() + n) {
          if (n == kMaxRing) return false;
          tets[size_t(n++)] = t;
        }
    }
    if (n < 3) return false;
    std::array<std::array<Entity, 2>, kMaxRing> pairs;
    for (int i = 0; i < n; ++i) {
      const Entity t = tets[size_t(i)];
      if (!free(t)) return false;
      std::array<Entity, 2> cd;
      int k = 0;
      for (Entity v : m_.vertices(t))
        if (v != a && v != b) cd[size_t(k++)] = v;
      if (orient3d(m_.point(a), m_.point(b), m_.point(cd[0]), m_.point(cd[1])) < 0)
        std::swap(cd[0], cd[1]);
      pairs[size_t(i)] = cd;
    }
    // The ring: each tet's second vertex is the next one's first.
    auto next = [&](Entity v) {
      for (int i = 0; i < n; ++i)
        if (pairs[size_t(i)][0] == v) return pairs[size_t(i)][1];
      return Entity{};
    };
    std::array<Entity, kMaxRing> q;
    q[0] = pairs[0][0];
    for (int i = 1; i < n; ++i) {
      q[size_t(i)] = next(q[size_t(i - 1)]);
      if (!q[size_t(i)].valid()) return false;
    }
    if (next(q[size_t(n - 1)]) != q[0]) return false;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (q[size_t(i)] == q[size_t(j)]) return false;
    // Nothing beats the tets there now unless all its new tets do: `floor`, their worst.
    // The programme skips what cannot beat it or the best split of the polygon found so far
    // (sparing most quality evaluations), which leaves every polygon whose best beats the
    // floor with the same value and split; a ring that cannot beat it is refused.
    r.old.clear();
    r.made.clear();
    r.before = kInf;
    for (int i = 0; i < n; ++i) r.before = std::min(r.before, cachedQuality(tets[size_t(i)]));
    const double floor = r.before;
    // Diagonals that are edges elsewhere would make a non-manifold mesh (looked up when
    // first needed: 1 exists, 0 not, -1 not known yet).
    std::array<signed char, kMaxRing * kMaxRing> diagonalExists;
    std::fill_n(diagonalExists.begin(), n * n, -1);  // the table is n by n
    auto diagonal = [&](int i, int k) {
      if (k == i + 1 || (i == 0 && k == n - 1)) return false;
      signed char& known = diagonalExists[i * n + k];
      if (known < 0) known = m_.findEdge(q[i], q[k]).valid();
      return known == 1;
    };
    // The worst of the two tets on triangle (qi, qj, qk), or -inf if that is at most `above`.
    auto triQuality = [&](int i, int j, int k, double above) {
      if (diagonal(i, j) || diagonal(j, k) || diagonal(i, k)) return -kInf;
      if (n == 3) {
        const Entity tri[3] = {q[0], q[1], q[2]};
        if (m_.findEntity(Topo::Triangle, tri).valid()) return -kInf;
      }
      const double first = quality({q[i], q[j], q[k], b}, above);
      if (first <= above) return -kInf;
      const double second = quality({q[i], q[k], q[j], a}, above);
      return second <= above ? -kInf : std::min(first, second);
    };
    std::array<double, kMaxRing * kMaxRing> best;
    std::array<int, kMaxRing * kMaxRing> choice;
    std::fill_n(best.begin(), n * n, kInf);
    std::fill_n(choice.begin(), n * n, -1);
    for (int len = 2; len < n; ++len)
      for (int i = 0; i + len < n; ++i) {
        const int k = i + len;
        double bk = -kInf;
        for (int j = i + 1; j < k; ++j) {
          const double bound = std::min(best[i * n + j], best[j * n + k]), above = std::max(bk, floor);
          if (bound <= above) continue;
          const double v = std::min(bound, triQuality(i, j, k, above));
          if (v > bk) bk = v, choice[i * n + k] = j;
        }
        best[i * n + k] = bk;
      }
    r.after = best[n - 1];
    if (!(r.after > 0) || !(r.after > floor)) return false;
    r.old.assign(tets.begin(), tets.begin() + n);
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
    r.old = {t0, t1};
    r.made.clear();
    r.before = std::min(cachedQuality(t0), cachedQuality(t1));
    r.after = kInf;
    // improve() takes only a plan that beats the tets there now by this much.
    const double needed = r.before * (1.0 + kMinGain);
    for (int i = 0; i < 3; ++i) {
      r.made.push_back({q, p, abc[i], abc[(i + 1) % 3]});
      r.after = std::min(r.after, quality(r.made.back(), needed));
      if (r.after <= needed) return false;
    }
    return r.after > 0;
  }

  void apply(const Reconnection& r) {
    const EntityId on = m_.classification(r.old[0]);
    // The new tets' vertices are all vertices of the old ones, and so are the ends of every
    // edge made or removed: stamping the old tets' vertices marks every change.
    ++clock_;
    for (Entity t : r.old)
      for (Entity v : m_.vertices(t)) {
        if (size_t(v.index) >= stamp_.size()) stamp_.resize(size_t(v.index) + 1, 0);
        stamp_[size_t(v.index)] = clock_;
      }
    mesh::removeCavity(m_, r.old);
    for (const auto& t : r.made) created_.push_back(m_.buildEntity(Topo::Tet, on, t));
  }

  /// Records that improve(t) found nothing now.
  void failed(Entity t) {
    if (size_t(t.index) >= failedAt_.size()) failedAt_.resize(size_t(t.index) + 1, 0);
    failedAt_[size_t(t.index)] = clock_ + 1;
  }

  /// True if improve(t) failed before and would fail again: nothing it reads has changed
  /// since. Positions do not move here, so that is the mesh's connectivity near t, and a
  /// reconnection changes tets, faces and edges only among its own vertices, which apply()
  /// stamps. improve(t) reads:
  /// - the tets around t's edges and across its faces: those with two or three of t's
  ///   vertices, changed only if two of t's vertices are stamped (a reused slot's tet has
  ///   all four stamped);
  /// - whether edges and triangles exist between the vertices of the ring of an edge ab of
  ///   t (vertices adjacent to both a and b, c and d among them), and the edge from d to
  ///   the tet across face abc: changed only if two vertices adjacent to both ends of one
  ///   of t's edges are stamped.
  bool knownToFail(Entity t) const {
    if (size_t(t.index) >= failedAt_.size() || failedAt_[size_t(t.index)] == 0) return false;
    const uint64_t since = failedAt_[size_t(t.index)] - 1;
    auto changed = [&](Entity v) { return size_t(v.index) < stamp_.size() && stamp_[size_t(v.index)] > since; };
    const auto tv = m_.vertices(t);
    int own = 0;
    for (Entity v : tv) own += changed(v);
    if (own >= 2) return false;
    // The stamped neighbours of each of t's vertices (few: most are not stamped).
    std::array<std::array<int32_t, kMaxStamped>, 4> stamped;
    std::array<int, 4> count{};
    for (int i = 0; i < 4; ++i)
      for (Entity e : m_.up(tv[i])) {
        const Entity w = m_.down(e, 0) == tv[i] ? m_.down(e, 1) : m_.down(e, 0);
        if (!changed(w)) continue;
        if (count[i] == kMaxStamped) return false;  // too many to follow: try again
        stamped[i][size_t(count[i]++)] = w.index;
      }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        int common = 0;
        for (int k = 0; k < count[i]; ++k)
          common += std::find(stamped[j].begin(), stamped[j].begin() + count[j], stamped[i][size_t(k)]) !=
                    stamped[j].begin() + count[j];
        if (common >= 2) return false;
      }
    return true;
  }

  /// The tets bad now among `before` (the last list) and the tets made since it: exactly
  /// badTets(), since a tet neither made nor bad before is unchanged (positions do not
  /// move here), in the same order.
  std::vector<Entity> stillBad(const std::vector<Entity>& before) {
    std::vector<Entity> out = before;
    out.insert(out.end(), created_.begin(), created_.end());
    created_.clear();
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    std::erase_if(out, [&](Entity t) { return !m_.alive(t) || !bad(t); });
    return out;
  }

  // The best reconnection around tet t that improves its neighbourhood; false if none.
  bool improve(Entity t) {
    qualities_.clear();
    Reconnection best, cand;
    bool found = false;
    auto consider = [&](bool planned) {
      if (!planned || !(cand.after > cand.before * (1.0 + kMinGain))) return;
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
  static constexpr double kMinGain = 1e-9;  // a reconnection must raise the worst quality by this factor
  static constexpr int kMaxStamped = 32;  // stamped neighbours followed per vertex
  mesh::Mesh& m_;
  const SliverOptions& o_;
  uint64_t clock_ = 0;              // reconnections made so far
  std::vector<uint64_t> stamp_;     // per vertex: the clock of the last one at it (0: none)
  std::vector<uint64_t> failedAt_;  // per tet: 1 + the clock when improve failed (0: never)
  std::vector<Entity> created_;     // tets made since the last stillBad
  mutable std::vector<std::pair<Entity, double>> qualities_;  // cachedQuality's, this improve()
};

}  // namespace

SliverStats removeSlivers(mesh::Mesh& m, const SliverOptions& options) {
  SliverStats stats;
  if (options.maxDihedralToFixDeg <= 0 && options.minLargeDihedralToFixDeg <= 0) return stats;
  Improver improver(m, options);
  std::vector<Entity> bad = options.candidates ? improver.badAmong(*options.candidates) : improver.badTets();
  stats.slivers = int(bad.size());
  for (int pass = 0; pass < options.passes && !bad.empty(); ++pass) {
    int made = 0;
    for (Entity t : bad) {
      // An earlier change may have deleted this tet (or reused its slot for a good one).
      if (!m.alive(t) || !improver.bad(t) || (options.skipKnownFailures && improver.knownToFail(t))) continue;
      ++stats.attempts;
      if (improver.improve(t))
        ++made;
      else
        improver.failed(t);
    }
    stats.swaps += made;
    bad = improver.stillBad(bad);
    if (made == 0) break;
  }
  stats.left = int(bad.size());
  stats.leftTets = std::move(bad);
  return stats;
}

}  // namespace galm::volume
