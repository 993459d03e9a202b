#include "layers/LayerCollisions.h"

#include <algorithm>
#include <limits>
#include <set>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include "common/Check.h"
#include "common/Memory.h"
#include "common/Parallel.h"

namespace galm::layers {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;

Point toCgal(const Vec3& p) { return Point(p.x(), p.y(), p.z()); }

// Whether two triangles intersect beyond the nodes they share (exact predicates).
bool intersectBeyondShared(const CheckedTriangle& a, const CheckedTriangle& b) {
  std::array<int, 3> inB{-1, -1, -1};  // for each corner of a, its index in b (or -1)
  int shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.nodes[i] == b.nodes[j]) inB[i] = j, ++shared;
  const std::array<Point, 3> pa = {toCgal(a.points[0]), toCgal(a.points[1]), toCgal(a.points[2])};
  const std::array<Point, 3> pb = {toCgal(b.points[0]), toCgal(b.points[1]), toCgal(b.points[2])};
  const K::Triangle_3 ta(pa[0], pa[1], pa[2]), tb(pb[0], pb[1], pb[2]);
  if (ta.is_degenerate() || tb.is_degenerate()) return false;
  if (shared == 0) return CGAL::do_intersect(ta, tb);
  if (shared == 3) return true;  // the same face twice
  if (shared == 1) {
    // Through the shared node v: they overlap iff the edge opposite v of one meets the other.
    int ia = 0;
    while (inB[ia] < 0) ++ia;
    const int jb = inB[ia];
    const K::Segment_3 sa(pa[(ia + 1) % 3], pa[(ia + 2) % 3]);
    const K::Segment_3 sb(pb[(jb + 1) % 3], pb[(jb + 2) % 3]);
    return CGAL::do_intersect(sa, tb) || CGAL::do_intersect(sb, ta);
  }
  // Two shared nodes (an edge u v): only a fold onto each other intersects, the third
  // corners coplanar and on the same side of the edge.
  int u = -1, v = -1, ra = -1;
  for (int i = 0; i < 3; ++i) {
    if (inB[i] < 0) ra = i;
    else if (u < 0) u = i;
    else v = i;
  }
  int rb = 0;
  while (rb == inB[u] || rb == inB[v]) ++rb;
  if (CGAL::orientation(pa[u], pa[v], pa[ra], pb[rb]) != CGAL::COPLANAR) return false;
  return CGAL::coplanar_orientation(pa[u], pa[v], pa[ra], pb[rb]) == CGAL::POSITIVE;
}

// Whether triangles a and b, sharing no node, are closer than d: the distance of two
// disjoint triangles is that of a corner of one to the other or of two of their edges.
bool closerThan(const CheckedTriangle& a, const CheckedTriangle& b, double d) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.nodes[i] == b.nodes[j]) return false;
  // Only faces across a gap of the cavity count: a layer top next to a lower one on the
  // same wall is close to it but faces the same way.
  const Vec3 ca = (a.points[0] + a.points[1] + a.points[2]) / 3.0;
  const Vec3 cb = (b.points[0] + b.points[1] + b.points[2]) / 3.0;
  const Vec3 na = (a.points[1] - a.points[0]).cross(a.points[2] - a.points[0]).normalized();
  const Vec3 nb = (b.points[1] - b.points[0]).cross(b.points[2] - b.points[0]).normalized();
  const double cosine = na.dot(nb);
  if (a.oriented && b.oriented) {
    if (cosine > -0.5 || (cb - ca).dot(na) <= 0 || (ca - cb).dot(nb) <= 0) return false;
  } else if (a.oriented || b.oriented) {
    const Vec3& n = a.oriented ? na : nb;
    const Vec3 ahead = a.oriented ? cb - ca : ca - cb;
    if (std::abs(cosine) < 0.5 || ahead.dot(n) <= 0) return false;
  } else if (std::abs(cosine) < 0.5) {
    return false;
  }
  const std::array<Point, 3> pa = {toCgal(a.points[0]), toCgal(a.points[1]), toCgal(a.points[2])};
  const std::array<Point, 3> pb = {toCgal(b.points[0]), toCgal(b.points[1]), toCgal(b.points[2])};
  const K::Triangle_3 ta(pa[0], pa[1], pa[2]), tb(pb[0], pb[1], pb[2]);
  if (ta.is_degenerate() || tb.is_degenerate()) return false;
  const double d2 = d * d;
  for (int i = 0; i < 3; ++i)
    if (CGAL::squared_distance(pa[i], tb) < d2 || CGAL::squared_distance(pb[i], ta) < d2)
      return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (CGAL::squared_distance(K::Segment_3(pa[i], pa[(i + 1) % 3]),
                                 K::Segment_3(pb[j], pb[(j + 1) % 3])) < d2)
        return true;
  return false;
}

// The pair test of findIntersectingTriangles: crossing, or too close while facing.
bool collide(const CheckedTriangle& a, const CheckedTriangle& b) {
  if (a.region >= 0 && b.region >= 0 && a.region != b.region) return false;
  for (int f : a.touchesFace)
    if (f >= 0 && f == b.onFace) return false;
  for (int f : b.touchesFace)
    if (f >= 0 && f == a.onFace) return false;
  const double clearance = std::max(a.clearance, b.clearance);
  // A top over a vertex of a model triangle rises from it: as close as its height there.
  bool atWall = false;
  if ((a.onFace < 0) != (b.onFace < 0))
    for (int64_t p : a.bases)
      for (int64_t q : b.bases) atWall = atWall || (p >= 0 && p == q);
  return intersectBeyondShared(a, b) || (clearance > 0 && !atWall && closerThan(a, b, clearance));
}

// The bounding box of t grown by its clearance.
Box3 grownBox(const CheckedTriangle& t) {
  Box3 b{t.points[0], t.points[0]};
  for (const Vec3& p : t.points) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  b.lo.array() -= t.clearance;
  b.hi.array() += t.clearance;
  return b;
}

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using RPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using RBox = bg::model::box<RPoint>;
using RValue = std::pair<RBox, int>;

RBox toRBox(const Box3& b) {
  return RBox(RPoint(b.lo.x(), b.lo.y(), b.lo.z()), RPoint(b.hi.x(), b.hi.y(), b.hi.z()));
}

}  // namespace

struct CollisionIndex::Impl {
  std::vector<CheckedTriangle> triangles;
  std::vector<Box3> bound;
  std::vector<char> active;
  bgi::rtree<RValue, bgi::rstar<16>> tree;
};

CollisionIndex::CollisionIndex(std::vector<CheckedTriangle> triangles,
                               const std::vector<Box3>& bound, std::vector<char> active)
    : impl_(std::make_unique<Impl>()) {
  GALM_CHECK(bound.size() == triangles.size() && active.size() == triangles.size(),
             "collision index: one bound and one flag per triangle");
  // The arrays' pages faulted in on all threads first (see prefault in Memory.h).
  std::vector<RValue> values;
  resizePrefaulted(values, triangles.size());
  parallelFor(triangles.size(), 8192, [&](size_t i) { values[i] = {toRBox(bound[i]), int(i)}; });
  impl_->tree = bgi::rtree<RValue, bgi::rstar<16>>(values.begin(), values.end());  // packed
  impl_->triangles = std::move(triangles);
  resizePrefaulted(impl_->bound, bound.size());
  parallelFor(bound.size(), 8192, [&](size_t i) { impl_->bound[i] = bound[i]; });
  impl_->active = std::move(active);
}

CollisionIndex::~CollisionIndex() = default;

int CollisionIndex::size() const { return int(impl_->triangles.size()); }

const CheckedTriangle& CollisionIndex::triangle(int i) const { return impl_->triangles[i]; }

void CollisionIndex::update(int i, const CheckedTriangle& t, bool active) {
  const Box3 b = grownBox(t), &in = impl_->bound[i];
  // A tolerance for the rounding of re-placed nodes: relative to the bound's size and its
  // distance from the origin (where rounding grows), in the model's units whatever they are.
  const double slack = 1e-9 * ((in.hi - in.lo).norm() + in.lo.cwiseAbs().maxCoeff() + in.hi.cwiseAbs().maxCoeff());
  GALM_CHECK((b.lo.array() >= in.lo.array() - slack).all() &&
                 (b.hi.array() <= in.hi.array() + slack).all(),
             "collision index: a triangle moved out of its bound");
  impl_->triangles[i] = t;
  impl_->active[i] = active ? 1 : 0;
}

std::vector<std::pair<int, int>> CollisionIndex::all(int maxPairs) const {
  // All active (the first check of a repair): the triangles as they are, not a copy of
  // them (on sphere200k the copy was 0.1 s of first-touch faults on one thread).
  const std::vector<char>& active = impl_->active;
  if (std::all_of(active.begin(), active.end(), [](char a) { return a != 0; }))
    return findIntersectingTriangles(impl_->triangles, maxPairs);
  std::vector<CheckedTriangle> list;
  std::vector<int> index;
  for (size_t i = 0; i < impl_->triangles.size(); ++i)
    if (active[i]) list.push_back(impl_->triangles[i]), index.push_back(int(i));
  std::vector<std::pair<int, int>> pairs = findIntersectingTriangles(list, maxPairs);
  for (auto& [i, j] : pairs) i = index[i], j = index[j];
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<int, int>> CollisionIndex::around(const std::vector<int>& moved,
                                                        int maxPairs) const {
  const std::set<int> movedSet(moved.begin(), moved.end());
  std::vector<std::pair<int, int>> pairs;
  std::vector<RValue> hits;
  for (int i : movedSet) {
    if (!impl_->active[i]) continue;
    const CheckedTriangle& a = impl_->triangles[i];
    hits.clear();
    impl_->tree.query(bgi::intersects(toRBox(grownBox(a))), std::back_inserter(hits));
    for (const RValue& h : hits) {
      const int j = h.second;
      // A pair of two moved triangles is tested once, from the lower index.
      if (j == i || !impl_->active[j] || (movedSet.count(j) && j < i)) continue;
      if (collide(a, impl_->triangles[j])) pairs.emplace_back(std::min(i, j), std::max(i, j));
      if (int(pairs.size()) >= maxPairs) break;
    }
    if (int(pairs.size()) >= maxPairs) break;
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<int, int>> findIntersectingTriangles(
    const std::vector<CheckedTriangle>& triangles, int maxPairs) {
  // The boxes' pages faulted in on all threads first (on one, their first touch was a
  // tenth of a second on sphere200k). Made in order on one thread: each box takes the next
  // number of CGAL's global counter, which breaks its ties.
  std::vector<Box> boxes;
  boxes.reserve(triangles.size());
  prefault(boxes.data(), triangles.size() * sizeof(Box));
  for (size_t i = 0; i < triangles.size(); ++i) {
    const auto& p = triangles[i].points;
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min({p[0][k], p[1][k], p[2][k]}) - triangles[i].clearance;
      hi[k] = std::max({p[0][k], p[1][k], p[2][k]}) + triangles[i].clearance;
    }
    boxes.emplace_back(lo, hi, int(i));
  }
  // The box intersection by slabs along x, in parallel: slab k owns the boxes whose lower
  // x lies in [cut[k], cut[k+1]) and also sees those that reach into it from below; a pair
  // is reported by the slab its x-overlap starts in (the larger of the two lower x), so by
  // one slab only: the one owning at least one of the two. The cuts are quantiles of the
  // lower x over a slab count set by the number of boxes alone, whatever the thread count.
  constexpr size_t kBoxesPerSlab = 16384, kMaxSlabs = 16;
  const size_t slabs = std::clamp<size_t>(boxes.size() / kBoxesPerSlab, 1, kMaxSlabs);
  std::vector<double> cut(slabs + 1);
  {
    std::vector<double> lowX;
    resizePrefaulted(lowX, boxes.size());
    parallelFor(boxes.size(), 8192, [&](size_t i) { lowX[i] = boxes[i].min_coord(0); });
    cut.front() = -std::numeric_limits<double>::infinity();
    cut.back() = std::numeric_limits<double>::infinity();
    for (size_t k = 1; k < slabs; ++k) {
      std::nth_element(lowX.begin(), lowX.begin() + ptrdiff_t(k * lowX.size() / slabs), lowX.end());
      cut[k] = lowX[k * lowX.size() / slabs];
    }
    std::sort(cut.begin(), cut.end());
  }
  std::vector<std::vector<std::pair<int, int>>> candidatesOfSlab(slabs);
  parallelFor(slabs, 1, [&](size_t k) {
    std::vector<Box> seen;
    for (const Box& b : boxes)
      if (b.max_coord(0) >= cut[k] && b.min_coord(0) < cut[k + 1]) seen.push_back(b);
    auto report = [&](const Box& a, const Box& b) {
      if (a.min_coord(0) < cut[k] && b.min_coord(0) < cut[k]) return;  // both from below
      const int i = a.info(), j = b.info();
      candidatesOfSlab[k].emplace_back(std::min(i, j), std::max(i, j));
    };
    // Closed boxes: triangles that only touch are still tested (exactly) rather than missed.
    CGAL::box_self_intersection_d(seen.begin(), seen.end(), report);
  });
  // The slabs' candidates joined in slab order, each slab copied in parallel.
  std::vector<size_t> startOfSlab(slabs + 1, 0);
  for (size_t k = 0; k < slabs; ++k) startOfSlab[k + 1] = startOfSlab[k] + candidatesOfSlab[k].size();
  std::vector<std::pair<int, int>> candidates;
  resizePrefaulted(candidates, startOfSlab.back());
  parallelFor(slabs, 1, [&](size_t k) {
    std::copy(candidatesOfSlab[k].begin(), candidatesOfSlab[k].end(), candidates.begin() + ptrdiff_t(startOfSlab[k]));
    candidatesOfSlab[k] = {};
  });
  // The exact tests in parallel; of the colliding pairs, the maxPairs smallest.
  std::vector<char> hit(candidates.size(), 0);
  parallelFor(candidates.size(), 4096, [&](size_t k) {
    hit[k] = collide(triangles[size_t(candidates[k].first)], triangles[size_t(candidates[k].second)]) ? 1 : 0;
  });
  std::vector<std::pair<int, int>> pairs;
  for (size_t k = 0; k < candidates.size(); ++k)
    if (hit[k]) pairs.push_back(candidates[k]);
  std::sort(pairs.begin(), pairs.end());
  if (pairs.size() > size_t(std::max(maxPairs, 0))) pairs.resize(size_t(std::max(maxPairs, 0)));
  return pairs;
}

}  // namespace galm::layers
