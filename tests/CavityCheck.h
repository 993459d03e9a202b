#pragma once
// The cavity the volume fill gets after the layers have grown, and a brute-force check that
// none of its faces cross (issue 5): every pair of triangles is tested, with the exact
// orientation predicate of common/Predicates.h and nothing of the spatial index or the
// CGAL tests that LayerCollisions uses, so that it checks that code rather than repeats it.
// Quadratic: for small cases only.

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "common/Predicates.h"
#include "mesh/Mesh.h"

namespace galm::cavitycheck {

/// A cavity face: corner points and the mesh vertex indices of the corners.
struct CavityTriangle {
  std::array<Vec3, 3> p;  ///< corners
  std::array<int, 3> v;   ///< corner vertex indices
};

/// The faces bounding the volume fill in a finished mesh: faces of exactly one fill tet
/// (layerOfTet -1) whose other side is a layer tet or nothing (a model face without
/// layers). These are the faces the layer stage handed to TetGen, kept as they were.
inline std::vector<CavityTriangle> cavityOf(const mesh::Mesh& m,
                                            const std::vector<int>& layerOfTet) {
  std::vector<CavityTriangle> out;
  for (mesh::Entity f : m.entities(2)) {
    int fill = 0, layer = 0;
    for (mesh::Entity r : m.up(f)) {
      if (r.topo != mesh::Topo::Tet) continue;
      const bool isLayer = r.index < int(layerOfTet.size()) && layerOfTet[r.index] >= 0;
      (isLayer ? layer : fill) += 1;
    }
    if (fill != 1 || layer > 1) continue;
    const auto vs = m.vertices(f);
    CavityTriangle t;
    for (int i = 0; i < 3; ++i) t.p[i] = m.point(vs[i]), t.v[i] = vs[i].index;
    out.push_back(t);
  }
  return out;
}

namespace detail {

inline int sign(double x) { return (x > 0) - (x < 0); }

// Exact orientation of (a, b, c) in the coordinate plane without axis `drop` (> 0:
// counter-clockwise), through orient3d on the projected points and a point above them.
inline int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  auto flat = [drop](const Vec3& x) {
    Vec3 y = x;
    y[drop] = 0;
    return y;
  };
  Vec3 up(0, 0, 0);
  up[drop] = 1;
  return sign(orient3d(flat(a), flat(b), flat(c), up));
}

// Whether the closed segments pq and rs meet, all four points in one plane (`drop`).
inline bool segmentsMeet2d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s, int drop) {
  const int o1 = orient2d(p, q, r, drop), o2 = orient2d(p, q, s, drop);
  const int o3 = orient2d(r, s, p, drop), o4 = orient2d(r, s, q, drop);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  // Touching or collinear: a point of one on the other (bounding-box test on the line).
  auto onSegment = [drop](const Vec3& a, const Vec3& b, const Vec3& x) {
    for (int k = 0; k < 3; ++k) {
      if (k == drop) continue;
      if (x[k] < std::min(a[k], b[k]) || x[k] > std::max(a[k], b[k])) return false;
    }
    return true;
  };
  return (o1 == 0 && onSegment(p, q, r)) || (o2 == 0 && onSegment(p, q, s)) ||
         (o3 == 0 && onSegment(r, s, p)) || (o4 == 0 && onSegment(r, s, q));
}

// Whether point x lies in the closed triangle abc, all in one plane.
inline bool insideTriangle2d(const Vec3& x, const std::array<Vec3, 3>& t, int drop) {
  const int o = orient2d(t[0], t[1], t[2], drop);
  if (o == 0) return false;  // degenerate: its edges decide
  for (int i = 0; i < 3; ++i)
    if (orient2d(t[i], t[(i + 1) % 3], x, drop) * o < 0) return false;
  return true;
}

// The axis to drop to project the plane of t without degenerating it.
inline int dominantAxis(const std::array<Vec3, 3>& t) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) > std::abs(n[k])) k = i;
  return k;
}

// Whether the closed segment pq meets the closed triangle t.
inline bool segmentMeetsTriangle(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t) {
  const int sp = sign(orient3d(t[0], t[1], t[2], p));
  const int sq = sign(orient3d(t[0], t[1], t[2], q));
  if (sp * sq > 0) return false;
  if (sp == 0 && sq == 0) {  // in the triangle's plane
    const int drop = dominantAxis(t);
    if (insideTriangle2d(p, t, drop) || insideTriangle2d(q, t, drop)) return true;
    for (int i = 0; i < 3; ++i)
      if (segmentsMeet2d(p, q, t[i], t[(i + 1) % 3], drop)) return true;
    return false;
  }
  // The segment reaches the plane; the line through it passes through the closed
  // triangle iff it sees the three edges turning the same way (or along one).
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    const int o = sign(orient3d(p, q, t[i], t[(i + 1) % 3]));
    pos += o > 0, neg += o < 0;
  }
  return pos == 0 || neg == 0;
}

}  // namespace detail

/// Whether two cavity triangles meet anywhere but in the corners they share and the edge
/// between two shared corners (closed sets: touching counts).
inline bool cavityTrianglesCross(const CavityTriangle& a, const CavityTriangle& b) {
  using namespace detail;
  for (int k = 0; k < 3; ++k) {  // bounding boxes apart: no contact
    const double alo = std::min({a.p[0][k], a.p[1][k], a.p[2][k]});
    const double ahi = std::max({a.p[0][k], a.p[1][k], a.p[2][k]});
    const double blo = std::min({b.p[0][k], b.p[1][k], b.p[2][k]});
    const double bhi = std::max({b.p[0][k], b.p[1][k], b.p[2][k]});
    if (ahi < blo || bhi < alo) return false;
  }
  std::array<int, 3> inB{-1, -1, -1};
  int shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.v[i] == b.v[j]) inB[i] = j, ++shared;
  if (shared == 3) return true;  // one face twice
  if (shared == 2) {
    // Across their common edge they meet only if folded onto each other: the two third
    // corners in one plane with the edge, on the same side of it.
    int ia = 0, ib = 0;
    while (inB[ia] >= 0) ++ia;
    while (b.v[ib] == a.v[0] || b.v[ib] == a.v[1] || b.v[ib] == a.v[2]) ++ib;
    const Vec3& u = a.p[(ia + 1) % 3];
    const Vec3& w = a.p[(ia + 2) % 3];
    if (sign(orient3d(u, w, a.p[ia], b.p[ib])) != 0) return false;
    const int drop = dominantAxis(a.p);
    return orient2d(u, w, a.p[ia], drop) * orient2d(u, w, b.p[ib], drop) > 0;
  }
  if (shared == 1) {
    // Beyond the shared corner they meet iff the edge opposite it in one meets the other.
    int ia = 0;
    while (inB[ia] < 0) ++ia;
    const int ib = inB[ia];
    return segmentMeetsTriangle(a.p[(ia + 1) % 3], a.p[(ia + 2) % 3], b.p) ||
           segmentMeetsTriangle(b.p[(ib + 1) % 3], b.p[(ib + 2) % 3], a.p);
  }
  // Disjoint corners: two triangles meet iff an edge of one meets the other.
  for (int i = 0; i < 3; ++i)
    if (segmentMeetsTriangle(a.p[i], a.p[(i + 1) % 3], b.p) ||
        segmentMeetsTriangle(b.p[i], b.p[(i + 1) % 3], a.p))
      return true;
  return false;
}

/// Every crossing pair (i, j), i < j, by testing all pairs.
inline std::vector<std::pair<int, int>> bruteForceCrossings(
    const std::vector<CavityTriangle>& t) {
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < t.size(); ++i)
    for (size_t j = i + 1; j < t.size(); ++j)
      if (cavityTrianglesCross(t[i], t[j])) pairs.emplace_back(int(i), int(j));
  return pairs;
}

}  // namespace galm::cavitycheck
