#include "volume/VertexImprovement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "common/Check.h"
#include "common/Predicates.h"
#include "mesh/Modify.h"
#include "mesh/Quality.h"
#include "volume/FlatTriangles.h"
#include "volume/SliverRemoval.h"

namespace galm::volume {

using mesh::Entity;
using mesh::Topo;

double foldQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double above) {
  return tetDihedralQuality(a, b, c, d, kFoldWeight, above);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Cavities larger than this are not tried (the search cost grows with the boundary).
constexpr size_t kMaxCavityTets = 48;
/// A cavity grows across a face whose star tet would be worse than this: a fold of about
/// 166 degrees or a flat angle of about 1.7 degrees.
constexpr double kGrowBelow = 0.03;
/// Cavities searched for the best vertex position, of the up to 18 tried per tet, before
/// the rest are searched too (only if none of these gives a better star).
constexpr size_t kSearched = 6;
/// A kept face is split under a cap's apex only if the apex's foot is this far inside it
/// (its smallest barycentric coordinate): nearer an edge, the split's triangles would be
/// needles, and the fold lies along that edge, not over the face.
constexpr double kMinFootBarycentric = 0.05;
/// Evaluations of one pattern search.
constexpr int kMaxEvaluations = 300;

/// Tets of one region and the triangles bounding them, each ordered so that the tets lie
/// on its positive side. For a smoothed vertex: its star and link.
struct Cavity {
  std::vector<Entity> tets;
  std::vector<std::array<Entity, 3>> boundary;
  std::vector<Entity> outside;  ///< the tet across each boundary triangle (or invalid)
  /// The order in which starQuality visits the boundary (empty: as listed), worst first at
  /// the search's start, so that a point no better than the best so far is seen to be so
  /// after a triangle or two.
  std::vector<int> order;
};

double largestDihedral(const mesh::Mesh& m, Entity t) {
  auto v = m.vertices(t);
  return mesh::tetMaxDihedralAngle(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
}

/// Compass search from x on f (to maximise), steps halving from `step`; returns f(x).
/// f(y, above) may return any value at most `above` when f(y) is at most that (the search
/// only takes a point better than the best so far, so it need not finish evaluating).
template <class F>
double patternSearch(const F& f, Vec3& x, double step) {
  static const double kDirections[14][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {-1, 1, 1}, {1, -1, 1}, {1, 1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, -1}};
  double best = f(x, -kInf);
  const double maxStep = step, minStep = step * 1e-3;
  int evaluations = 0, last = 0;
  while (step > minStep && evaluations < kMaxEvaluations) {
    bool moved = false;
    // The direction that last succeeded is tried first, with a longer step.
    for (int k = 0; k < 14 && !moved; ++k) {
      const int i = (last + k) % 14;
      const auto& d = kDirections[i];
      const Vec3 y = x + step * Vec3(d[0], d[1], d[2]).normalized();
      const double v = f(y, best);
      ++evaluations;
      if (v > best) best = v, x = y, moved = true, last = i;
    }
    step = moved ? std::min(2 * step, maxStep) : 0.5 * step;
  }
  return best;
}

class Improver {
 public:
  Improver(mesh::Mesh& m, const VertexImprovementOptions& o) : m_(m), o_(o) {}

  bool free(Entity t) const { return t.topo == Topo::Tet && !(o_.isFixed && o_.isFixed(t)); }

  bool bad(Entity t) const {
    return free(t) && o_.minLargeDihedralToFixDeg > 0 &&
           largestDihedral(m_, t) > o_.minLargeDihedralToFixDeg;
  }

  std::vector<Entity> badTets() const {
    std::vector<Entity> out;
    for (Entity t : m_.entities(3))
      if (bad(t)) out.push_back(t);
    return out;
  }

  double quality(Entity t) const {
    auto v = m_.vertices(t);
    return foldQuality(m_.point(v[0]), m_.point(v[1]), m_.point(v[2]), m_.point(v[3]));
  }

  /// The tets bad now: exactly badTets() in its order, found among `before` (the last list)
  /// and the tets at the vertices moved or inserted since, which are the only tets whose
  /// shape changed or that are new (an insertion's tets all have its vertex); after a kept
  /// face split, whose changes are not tracked so, by a scan of all tets.
  std::vector<Entity> stillBad(const std::vector<Entity>& before) {
    std::vector<Entity> out;
    if (rescan_) {
      out = badTets();
    } else {
      out = before;
      addTetsAt(touched_, out);
      std::erase_if(out, [&](Entity t) { return !m_.alive(t) || !bad(t); });
    }
    allTouched_.insert(allTouched_.end(), touched_.begin(), touched_.end());
    splitAny_ = splitAny_ || rescan_;
    rescan_ = false;
    touched_.clear();
    return out;
  }

  /// Adds the tets at the live vertices `at` to out, then sorts it and drops repeats.
  void addTetsAt(const std::vector<Entity>& at, std::vector<Entity>& out) const {
    for (Entity v : at)
      if (m_.alive(v))
        for (Entity e : m_.up(v))
          for (Entity f : m_.up(e))
            for (Entity t : m_.up(f)) out.push_back(t);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  /// The bad ones of sorted tets `among`, in their order.
  std::vector<Entity> badAmong(const std::vector<Entity>& among) const {
    std::vector<Entity> out;
    for (Entity t : among)
      if (m_.alive(t) && bad(t)) out.push_back(t);
    return out;
  }

  /// What the whole call changed, for VertexImprovementStats (after the last stillBad).
  void reportChanges(VertexImprovementStats& stats) const {
    stats.changedAll = splitAny_;
    if (!splitAny_) addTetsAt(allTouched_, stats.changed);
  }

  /// The tet across face f from tet t, if the fill may change it (same region, free, and
  /// f not on a model face); else invalid.
  Entity changeableAcross(Entity f, Entity t) const {
    if (m_.classification(f).dim != 3) return {};
    for (Entity u : m_.up(f))
      if (u != t) return free(u) && m_.classification(u) == m_.classification(t) ? u : Entity{};
    return {};
  }

  /// True if one of t's faces that must stay (on a model face, or against a tet that may
  /// not change) has an angle above the bound.
  bool onFlatBoundaryTriangle(Entity t) const {
    for (Entity f : m_.downs(t)) {
      if (changeableAcross(f, t).valid()) continue;
      auto v = m_.vertices(f);
      if (maxTriangleAngleDeg(m_.point(v[0]), m_.point(v[1]), m_.point(v[2])) >
          o_.minLargeDihedralToFixDeg)
        return true;
    }
    return false;
  }

  /// Fills c's boundary from c.tets; false unless it bounds a ball (every edge on two
  /// triangles, no vertex where the boundary pinches, Euler characteristic 2: a pinched
  /// or hollow cavity has no valid star). Where it does not, `defects` gets the edges on
  /// more than two triangles and the pinching vertices.
  bool computeBoundary(Cavity& c, std::vector<Entity>* defects = nullptr) const {
    c.boundary.clear();
    c.outside.clear();
    c.order.clear();
    // Sorted vectors rather than maps (this runs for every cavity grown): the edges of the
    // boundary triangles, each once per use, and (vertex, triangle) for every corner; both
    // visited in the maps' order, so that the defects come out in it.
    std::vector<std::pair<Entity, Entity>> edgeUses;
    std::vector<std::pair<Entity, int>> trianglesAt;
    for (Entity x : c.tets) {
      auto xv = m_.vertices(x);
      for (Entity f : m_.downs(x)) {
        Entity other;
        for (Entity u : m_.up(f))
          if (u != x) other = u;
        if (other.valid() && std::binary_search(c.tets.begin(), c.tets.end(), other)) continue;
        auto fv = m_.vertices(f);
        std::array<Entity, 3> tri{fv[0], fv[1], fv[2]};
        Entity opposite;
        for (Entity w : xv)
          if (w != tri[0] && w != tri[1] && w != tri[2]) opposite = w;
        if (orient3d(m_.point(tri[0]), m_.point(tri[1]), m_.point(tri[2]),
                     m_.point(opposite)) < 0)
          std::swap(tri[1], tri[2]);
        for (int k = 0; k < 3; ++k) {
          edgeUses.push_back(std::minmax(tri[k], tri[(k + 1) % 3]));
          trianglesAt.emplace_back(tri[k], int(c.boundary.size()));
        }
        c.boundary.push_back(tri);
        c.outside.push_back(changeableAcross(f, x));
      }
    }
    std::sort(edgeUses.begin(), edgeUses.end());
    std::sort(trianglesAt.begin(), trianglesAt.end());
    bool ball = true;
    size_t edges = 0;
    for (size_t i = 0; i < edgeUses.size();) {
      size_t j = i;
      while (j < edgeUses.size() && edgeUses[j] == edgeUses[i]) ++j;
      ++edges;
      if (j - i != 2) {
        ball = false;
        if (defects) defects->push_back(m_.findEdge(edgeUses[i].first, edgeUses[i].second));
      }
      i = j;
    }
    if (!ball) return false;
    // The triangles at each vertex must form one fan (connected across their edges).
    size_t vertices = 0;
    std::vector<int> tris, group;
    for (size_t i = 0; i < trianglesAt.size();) {
      const Entity v = trianglesAt[i].first;
      tris.clear();
      for (; i < trianglesAt.size() && trianglesAt[i].first == v; ++i) tris.push_back(trianglesAt[i].second);
      ++vertices;
      group.resize(tris.size());
      for (size_t k = 0; k < tris.size(); ++k) group[k] = int(k);
      bool merged = true;
      while (merged) {
        merged = false;
        for (size_t k = 0; k < tris.size(); ++k)
          for (size_t l = k + 1; l < tris.size(); ++l) {
            if (group[k] == group[l]) continue;
            int shared = 0;
            for (Entity a : c.boundary[size_t(tris[k])])
              for (Entity b : c.boundary[size_t(tris[l])]) shared += a == b;
            if (shared < 2) continue;
            const int from = std::max(group[k], group[l]), to = std::min(group[k], group[l]);
            for (int& g : group)
              if (g == from) g = to;
            merged = true;
          }
      }
      if (std::any_of(group.begin(), group.end(), [](int g) { return g != 0; })) {
        ball = false;
        if (defects) defects->push_back(v);
      }
    }
    if (!ball) return false;
    return int(vertices) - int(edges) + int(c.boundary.size()) == 2;
  }

  /// The changeable tets of t's region around mesh entity e (an edge or a vertex).
  void addAround(Entity e, Entity t, std::vector<Entity>& out) const {
    std::vector<Entity> edges;
    if (e.topo == Topo::Vertex)
      edges.assign(m_.up(e).begin(), m_.up(e).end());
    else
      edges.push_back(e);
    for (Entity edge : edges)
      for (Entity f : m_.up(edge))
        for (Entity u : m_.up(f))
          if (free(u) && m_.classification(u) == m_.classification(t)) out.push_back(u);
  }

  /// The worst foldQuality of the star of x over c's boundary; below -1 (and growing as x
  /// nears their planes) if x is behind some boundary triangles, so that a search walks
  /// into the cavity's kernel. Once the value is known to be at most `above`, what has been
  /// found so far is returned: the worst only falls as triangles are added, and a triangle
  /// behind x makes the value negative, below any worst.
  double starQuality(const Cavity& c, const Vec3& x, double above = -kInf) const {
    double worst = kInf;
    const size_t n = c.boundary.size();
    for (size_t s = 0; s < n; ++s) {
      const auto& tri = c.boundary[c.order.empty() ? s : size_t(c.order[s])];
      const Vec3 &a = m_.point(tri[0]), &b = m_.point(tri[1]), &d = m_.point(tri[2]);
      // Negative exactly where x is behind the triangle (orient3d <= 0).
      const double q = foldQuality(a, b, d, x, above);
      if (q < 0) return behindValue(c, x, above);
      worst = std::min(worst, q);
      if (worst <= above) return worst;
    }
    return worst;
  }

  /// starQuality where x is behind some boundary triangle: -1 less the sum over those
  /// triangles, in the boundary's own order (so that the sum does not depend on `order`).
  double behindValue(const Cavity& c, const Vec3& x, double above) const {
    double behind = 0;
    for (const auto& tri : c.boundary) {
      const Vec3 &a = m_.point(tri[0]), &b = m_.point(tri[1]), &d = m_.point(tri[2]);
      if (orient3d(a, b, d, x) > 0) continue;
      const Vec3 n = (b - a).cross(d - a);
      const double len = n.norm();
      behind += len > 0 ? 1e-12 + std::max(0.0, -n.dot(x - a) / len) / std::sqrt(len) : 1.0;
      if (-1.0 - behind <= above) break;
    }
    return -1.0 - behind;
  }

  /// Sets c's order: its boundary triangles by their star tet's foldQuality at x, worst
  /// (and behind x) first.
  void orderFrom(Cavity& c, const Vec3& x) const {
    std::vector<double> value(c.boundary.size());
    for (size_t i = 0; i < c.boundary.size(); ++i) {
      const auto& tri = c.boundary[i];
      const Vec3 &a = m_.point(tri[0]), &b = m_.point(tri[1]), &d = m_.point(tri[2]);
      value[i] = orient3d(a, b, d, x) <= 0 ? -1.0 : foldQuality(a, b, d, x);
    }
    c.order.resize(c.boundary.size());
    for (size_t i = 0; i < c.order.size(); ++i) c.order[i] = int(i);
    std::stable_sort(c.order.begin(), c.order.end(), [&](int i, int j) { return value[size_t(i)] < value[size_t(j)]; });
  }

  double sizeOf(const Cavity& c) const {
    Vec3 lo = m_.point(c.boundary[0][0]), hi = lo;
    for (const auto& tri : c.boundary)
      for (Entity v : tri) lo = lo.cwiseMin(m_.point(v)), hi = hi.cwiseMax(m_.point(v));
    return (hi - lo).norm();
  }

  double worstOf(const Cavity& c) const {
    double q = kInf;
    for (Entity u : c.tets) q = std::min(q, quality(u));
    return q;
  }

  // --- Smoothing ---------------------------------------------------------------------

  /// Moves interior vertex v to the best position for its star; false if it cannot move
  /// (not interior, next to a fixed tet) or no position is better.
  bool smooth(Entity v) {
    if (m_.classification(v).dim != 3) return false;
    Cavity star;
    std::set<Entity> tets;
    for (Entity e : m_.up(v))
      for (Entity f : m_.up(e))
        for (Entity t : m_.up(f)) tets.insert(t);
    for (Entity t : tets)
      if (!free(t)) return false;
    star.tets.assign(tets.begin(), tets.end());
    // The link: the faces of the star opposite v, oriented towards v.
    for (Entity t : star.tets)
      for (Entity f : m_.downs(t)) {
        auto fv = m_.vertices(f);
        if (fv[0] == v || fv[1] == v || fv[2] == v) continue;
        std::array<Entity, 3> tri{fv[0], fv[1], fv[2]};
        if (orient3d(m_.point(tri[0]), m_.point(tri[1]), m_.point(tri[2]), m_.point(v)) < 0)
          std::swap(tri[1], tri[2]);
        star.boundary.push_back(tri);
      }
    const double before = worstOf(star);
    Vec3 x = m_.point(v);
    orderFrom(star, x);
    const double after =
        patternSearch([&](const Vec3& y, double above) { return starQuality(star, y, above); }, x,
                      0.1 * sizeOf(star));
    if (!(after > before * (1.0 + 1e-6))) return false;
    m_.setPoint(v, x, Vec2::Zero());
    touched_.push_back(v);
    return true;
  }

  // --- Insertion ---------------------------------------------------------------------

  /// The cavity of a vertex at x: from t, every changeable tet across a boundary triangle
  /// whose star tet would be inverted or below growBelow; false if it grows too large.
  bool grow(Entity t, const Vec3& x, double growBelow, Cavity& c) const {
    c.tets = {t};
    for (;;) {
      std::vector<Entity> add, defects;
      if (!computeBoundary(c, &defects)) {
        // Close the cavity around the edges and vertices where it is not a ball.
        for (Entity e : defects)
          if (e.valid()) addAround(e, t, add);
      } else {
        for (size_t i = 0; i < c.boundary.size(); ++i) {
          if (!c.outside[i].valid()) continue;
          const auto& tri = c.boundary[i];
          const Vec3 &a = m_.point(tri[0]), &b = m_.point(tri[1]), &d = m_.point(tri[2]);
          // Across a face whose star tet would be inverted, or bad and worse than the
          // tet there now (growing into bad tets would not end).
          // (A star tet that is not inverted has a foldQuality of at least 0, so with
          // growBelow 0 only the orientation decides.)
          if (orient3d(a, b, d, x) <= 0) {
            add.push_back(c.outside[i]);
            continue;
          }
          if (growBelow <= 0) continue;
          const double star = foldQuality(a, b, d, x);
          if (star < growBelow && star < quality(c.outside[i])) add.push_back(c.outside[i]);
        }
        if (add.empty()) return true;
      }
      const size_t size = c.tets.size();
      for (Entity u : add) c.tets.push_back(u);
      std::sort(c.tets.begin(), c.tets.end());
      c.tets.erase(std::unique(c.tets.begin(), c.tets.end()), c.tets.end());
      if (c.tets.size() == size || c.tets.size() > kMaxCavityTets) return false;
    }
  }

  /// Starting positions for a new vertex in t: its centroid, and each face's centroid
  /// moved off the face to either side by half its size (a fold against a kept triangle
  /// needs the vertex well off that triangle's plane).
  std::vector<Vec3> starts(Entity t) const {
    auto tv = m_.vertices(t);
    Vec3 centroid = Vec3::Zero();
    for (Entity v : tv) centroid += m_.point(v) / 4.0;
    std::vector<Vec3> out{centroid};
    for (Entity f : m_.downs(t)) {
      auto fv = m_.vertices(f);
      const Vec3 &a = m_.point(fv[0]), &b = m_.point(fv[1]), &c = m_.point(fv[2]);
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      n.normalize();
      if (n.dot(centroid - a) < 0) n = -n;
      const double size = ((b - a).norm() + (c - b).norm() + (a - c).norm()) / 6.0;
      const Vec3 mid = (a + b + c) / 3.0;
      out.push_back(mid + size * n);
      out.push_back(mid - size * n);
    }
    return out;
  }

  void insert(const Cavity& c, const Vec3& x) {
    const EntityId region = m_.classification(c.tets[0]);
    mesh::removeCavity(m_, c.tets);
    const Entity p = m_.createVertex(x, region);
    for (const auto& tri : c.boundary) {
      const Entity tet[4] = {tri[0], tri[1], tri[2], p};
      m_.buildEntity(Topo::Tet, region, tet);
    }
    touched_.push_back(p);
  }

  /// Inserts a vertex in the best cavity around t; false if none improves on its tets.
  /// With atLeast: only if its star's worst is at least that good.
  bool insertAt(Entity t, double atLeast = 0) {
    Cavity best, c;
    Vec3 bestX = Vec3::Zero();
    double bestGain = 0;
    // Every start and growth rule gives a cavity; the search (the costly part) runs on the
    // few whose star is best at the start.
    struct Candidate {
      double value;
      int order;
      Vec3 x;
      double growBelow;
      Cavity cavity;  // grown at x, kept for the search
    };
    std::vector<Candidate> candidates;
    for (const Vec3& start : starts(t))
      for (double growBelow : {0.0, kGrowBelow})
        if (grow(t, start, growBelow, c)) {
          const double value = starQuality(c, start);
          candidates.push_back({value, int(candidates.size()), start, growBelow, std::move(c)});
          c = Cavity();
        }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.value != b.value ? a.value > b.value : a.order < b.order;
    });
    // The best starts first; the others only if none of those helps: a start's value says
    // little where the cavity on the good side must grow past tets that are bad now (a
    // sliver in a shallow valley of kept faces, whose cavity off the faces starts inverted).
    for (size_t i = 0; i < candidates.size(); ++i) {
      if (i == kSearched && !best.tets.empty()) break;
      Candidate& k = candidates[i];
      Vec3 x = k.x;
      c = std::move(k.cavity);
      // Search, then regrow for the position found, and search again.
      orderFrom(c, x);
      patternSearch([&](const Vec3& y, double above) { return starQuality(c, y, above); }, x, 0.1 * sizeOf(c));
      if (!grow(t, x, k.growBelow, c)) continue;
      orderFrom(c, x);
      patternSearch([&](const Vec3& y, double above) { return starQuality(c, y, above); }, x, 0.1 * sizeOf(c));
      const double after = starQuality(c, x), before = worstOf(c);
      if (after > before * (1.0 + 1e-6) && after >= atLeast && after - before > bestGain)
        bestGain = after - before, best = c, bestX = x;
    }
    if (best.tets.empty()) return false;
    insert(best, bestX);
    return true;
  }

  // --- Kept face split ---------------------------------------------------------------

  /// The barycentric coordinates of x's projection onto the plane of triangle (a, b, c).
  static Vec3 barycentric(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.squaredNorm();
    if (nn == 0) return Vec3(-1, -1, -1);
    return Vec3((c - b).cross(x - b).dot(n), (a - c).cross(x - c).dot(n),
                (b - a).cross(x - a).dot(n)) / nn;
  }

  /// Splits the model-face triangle that t's opposite vertex stands over (face split,
  /// A.2), with the tets on both sides of it; false if the fill has no fixed tets, t has
  /// no such triangle free of fixed tets, its opposite vertex is not interior, or the
  /// split does not raise t's worst foldQuality without lowering the worst of the tets
  /// across. Beside boundary layers, an interior vertex can be held a hair over a face (a
  /// layer node, or a fill vertex whose star is squeezed between the layers and the face)
  /// over a triangle that must stay: that cap has no other fix, its folds are at the
  /// apex's edges, and a split under the apex turns them into the base's corner angles
  /// there. (Without layers, or with the apex on a model face, the cap lies in a thin gap
  /// between two walls, which the thin-section method rebuilds from the walls' triangles
  /// as Gmsh made them: a split would put obtuse triangles into them.) The split point
  /// starts at the apex's foot and is searched on the CAD face for the best worst tet on
  /// t's side, with no new triangle flat (maxSplitTriangleAngleDeg). Across the face, one
  /// new tet may come out worse (the split point caps it where the vertex across stands
  /// over a corner of the triangle, as a layer's first node does): a vertex is then
  /// inserted there, and without one that helps, the split is undone by collapsing it.
  bool splitKeptFace(Entity t, VertexImprovementStats& stats) {
    if (!o_.closestPoint || !o_.isFixed) return false;
    const auto tv = m_.vertices(t);
    const double before = quality(t);
    for (Entity f : m_.downs(t)) {
      const EntityId on = m_.classification(f);
      if (on.dim != 2) continue;
      const auto up = m_.up(f);
      if (!std::all_of(up.begin(), up.end(), [&](Entity u) { return free(u); })) continue;
      const auto fv = m_.vertices(f);
      Entity apex;
      for (Entity v : tv)
        if (v != fv[0] && v != fv[1] && v != fv[2]) apex = v;
      if (m_.classification(apex).dim != 3) continue;
      const Vec3 &a = m_.point(fv[0]), &b = m_.point(fv[1]), &c = m_.point(fv[2]);
      const Vec3 n = (b - a).cross(c - a).normalized();
      const Vec3 foot = m_.point(apex) - n.dot(m_.point(apex) - a) * n;
      if (barycentric(a, b, c, foot).minCoeff() < kMinFootBarycentric) continue;
      // The split at y's image x on the CAD face: each tet on f becomes three, one per
      // corner of f replaced by x (same orientation). Its value is the worst of t's three
      // (below -1 outside the triangle's inner part, so that the search walks back in);
      // `worseAcross` counts the new tets across f below min(their tet's, t's quality).
      int worseAcross = 0;
      auto splitQuality = [&](const Vec3& y, Vec3& x, Vec2& param) {
        const Vec3 inPlane = y - n.dot(y - a) * n;
        if (!o_.closestPoint(on, inPlane, x, param)) return -kInf;
        const double margin = barycentric(a, b, c, x).minCoeff() - kMinFootBarycentric;
        if (margin < 0) return -1.0 + margin;
        const double flat = std::max({maxTriangleAngleDeg(a, b, x), maxTriangleAngleDeg(b, c, x),
                                      maxTriangleAngleDeg(c, a, x)}) -
                            o_.maxSplitTriangleAngleDeg;
        if (flat > 0) return -1.0 - flat;
        double value = kInf;
        worseAcross = 0;
        for (Entity u : up) {
          const auto uv = m_.vertices(u);
          const double floor = std::min(quality(u), before) * (1.0 - 1e-9);
          for (Entity corner : fv) {
            Vec3 p[4];
            for (int k = 0; k < 4; ++k) p[k] = uv[k] == corner ? x : m_.point(uv[k]);
            const double q = foldQuality(p[0], p[1], p[2], p[3]);
            if (u == t)
              value = std::min(value, q);
            else
              worseAcross += q < floor;
          }
        }
        return value;
      };
      Vec3 y = foot, x;
      Vec2 param;
      const double size = ((b - a).norm() + (c - b).norm() + (a - c).norm()) / 3.0;
      // Evaluated in full (it also counts worseAcross for the point last evaluated).
      patternSearch([&](const Vec3& z, double) { return splitQuality(z, x, param); }, y, 0.1 * size);
      if (!(splitQuality(y, x, param) > before * (1.0 + 1e-6)) || worseAcross > 1) continue;
      double floor = before;
      for (Entity u : up) floor = std::min(floor, quality(u));
      floor *= 1.0 - 1e-9;
      const std::optional<Entity> split = mesh::splitFace(m_, f, x, param);
      if (!split) continue;
      rescan_ = true;
      if (worseAcross == 0) return true;
      Entity worse;
      for (Entity u : m_.computeAdjacent(*split, 3)) {
        const auto uv = m_.vertices(u);
        if (std::find(uv.begin(), uv.end(), apex) == uv.end() && quality(u) < floor) worse = u;
      }
      if (worse.valid() && insertAt(worse, floor)) {
        ++stats.inserted;
        return true;
      }
      // Undone: x merges into a corner, which gives back f and its tets.
      GALM_CHECK(mesh::collapseEdge(m_, m_.findEdge(*split, fv[0]), *split),
                 "a kept face split could not be undone");
      return false;
    }
    return false;
  }

  /// Smooths t's interior vertices, then (with `search`) inserts a vertex if t is still
  /// bad, then splits a kept face under it if it is still bad.
  int improve(Entity t, VertexImprovementStats& stats, bool search) {
    int changes = 0;
    for (Entity v : m_.vertices(t)) {
      if (!m_.alive(t)) break;
      if (smooth(v)) ++stats.moved, ++changes;
    }
    if (!search) return changes;
    if (o_.insertVertices && m_.alive(t) && bad(t) && insertAt(t)) ++stats.inserted, ++changes;
    if (m_.alive(t) && bad(t) && splitKeptFace(t, stats)) ++stats.splitFaces, ++changes;
    return changes;
  }

 private:
  mesh::Mesh& m_;
  const VertexImprovementOptions& o_;
  std::vector<Entity> touched_;  // vertices moved or inserted since the last stillBad
  bool rescan_ = false;          // a kept face was split since then
  std::vector<Entity> allTouched_;  // touched_ of the stillBad calls so far
  bool splitAny_ = false;           // rescan_ of the stillBad calls so far
};

}  // namespace

VertexImprovementStats improveByVertices(mesh::Mesh& m, const VertexImprovementOptions& options) {
  VertexImprovementStats stats;
  if (options.minLargeDihedralToFixDeg <= 0) return stats;
  Improver improver(m, options);
  std::vector<Entity> bad = options.candidates ? improver.badAmong(*options.candidates) : improver.badTets();
  stats.bad = int(bad.size());
  const int passes = options.passes;
  // Tets that a pass could not change, with their neighbours (by vertices: the tet's and
  // each neighbour's across a face): the next passes only smooth them while those stay,
  // without the cavity searches (every start searched, for every pass, on folds no
  // interior change can remove, such as a thin wall one tet through), which would fail
  // again; a change next to one gives it the searches again. Smoothing is always tried:
  // it depends on where the neighbours' vertices have moved since.
  std::set<std::array<int32_t, 8>> unchanged;
  auto key = [&m](Entity t) {
    const auto v = m.vertices(t);
    std::array<int32_t, 8> k{v[0].index, v[1].index, v[2].index, v[3].index, -1, -1, -1, -1};
    std::sort(k.begin(), k.begin() + 4);
    int i = 4;
    for (Entity f : m.downs(t)) {
      for (Entity u : m.up(f)) {
        if (u == t) continue;
        for (Entity w : m.vertices(u))
          if (w != v[0] && w != v[1] && w != v[2] && w != v[3]) k[size_t(i)] = w.index;
      }
      ++i;
    }
    std::sort(k.begin() + 4, k.end());
    return k;
  };
  for (int pass = 0; pass < passes && !bad.empty(); ++pass) {
    int made = 0;
    for (Entity t : bad) {
      // An earlier change may have replaced this tet (or reused its slot).
      if (!m.alive(t) || !improver.bad(t)) continue;
      const std::array<int32_t, 8> k = key(t);
      const int changes = improver.improve(t, stats, unchanged.count(k) == 0);
      if (changes == 0) unchanged.insert(k);
      made += changes;
    }
    bad = improver.stillBad(bad);
    if (made == 0) break;
  }
  stats.left = int(bad.size());
  for (Entity t : bad) stats.leftOnFlatBoundaryTriangles += improver.onFlatBoundaryTriangle(t);
  stats.leftTets = std::move(bad);
  improver.reportChanges(stats);
  return stats;
}

}  // namespace galm::volume
