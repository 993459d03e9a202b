#include "layers/LayerCollisions.h"

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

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

}  // namespace

std::vector<std::pair<int, int>> findIntersectingTriangles(
    const std::vector<CheckedTriangle>& triangles, int maxPairs) {
  std::vector<Box> boxes;
  boxes.reserve(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const auto& p = triangles[i].points;
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min({p[0][k], p[1][k], p[2][k]}) - triangles[i].clearance;
      hi[k] = std::max({p[0][k], p[1][k], p[2][k]}) + triangles[i].clearance;
    }
    boxes.emplace_back(lo, hi, int(i));
  }
  std::vector<std::pair<int, int>> pairs;
  auto report = [&](const Box& a, const Box& b) {
    if (int(pairs.size()) >= maxPairs) return;
    const int i = a.info(), j = b.info();
    const double clearance = std::max(triangles[i].clearance, triangles[j].clearance);
    if (intersectBeyondShared(triangles[i], triangles[j]) ||
        (clearance > 0 && closerThan(triangles[i], triangles[j], clearance)))
      pairs.emplace_back(std::min(i, j), std::max(i, j));
  };
  // Closed boxes: triangles that only touch are still tested (exactly) rather than missed.
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace galm::layers
