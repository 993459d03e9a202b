#include "layers/LayerConstructs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "common/Check.h"
#include "common/Parallel.h"
#include "layers/MeshManifolds.h"

namespace galm::layers {

namespace {

// Items per parallel chunk of the blends' searches (a few mesh walks each).
constexpr size_t kBlendSearchChunk = 4096;

using mesh::Entity;

double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Rotation of unit vector d about unit axis k by angle t (Rodrigues).
Vec3 rotate(const Vec3& d, const Vec3& k, double t) {
  return d * std::cos(t) + k.cross(d) * std::sin(t) + k * k.dot(d) * (1 - std::cos(t));
}

double curveHeightOf(const GrowthCurve& c) {
  return c.nodes.size() < 2 ? 0.0 : (c.nodes.back() - c.nodes.front()).norm();
}

// The fans of one layered surface: per vertex and pair of curves, the curves from the lower
// index to the higher, extra blend curves in between (eq. 7.2).
class Fans {
 public:
  Fans(const std::vector<GrowthCurve>& curves, std::vector<Vec3>& direction,
       const std::vector<double>& meshSize, const MakeBlendCurve& make,
       const BlendOptions& options)
      : curves_(curves), direction_(direction), meshSize_(meshSize), make_(make),
        options_(options) {}

  // The fan at vertex v from curve a to curve b (both ends included). `outward` is a
  // direction into the gap, used only where a and b are opposite (a folded free edge).
  std::vector<int> between(Entity v, int a, int b, const Vec3& outward) {
    if (a == b) return {a};
    const auto key = std::make_tuple(v.index, std::min(a, b), std::max(a, b));
    auto it = fans_.find(key);
    if (it == fans_.end()) it = fans_.emplace(key, make(v, std::min(a, b), std::max(a, b), outward)).first;
    std::vector<int> f = it->second;
    if (a > b) std::reverse(f.begin(), f.end());
    return f;
  }

  int extraCurves() const { return extra_; }

 private:
  std::vector<int> make(Entity v, int a, int b, const Vec3& outward) {
    std::vector<int> fan{a};
    // No references into curves_ are kept: make_ appends to it.
    const int na = curves_[a].layerCount(), nb = curves_[b].layerCount();
    const double height = std::min(curveHeightOf(curves_[a]), curveHeightOf(curves_[b]));
    if (options_.extraCurves && na > 0 && nb > 0) {
      const Vec3 da = direction_[a], db = direction_[b];
      const double theta = angleBetween(da, db);
      const double h = meshSize_[v.index];
      const double sector = options_.maxSectorDeg * std::numbers::pi / 180.0;
      // Eq. 7.2: the outer arc H theta split into pieces near the mesh size h, and no
      // sector wider than the largest angle a blend cell stays well shaped with.
      int pieces = int(std::ceil(theta / sector - 1e-9));
      if (h > 0) pieces = std::max(pieces, int(std::ceil(height * theta / h - 1e-9)));
      pieces = std::clamp(pieces, 1, 16);
      Vec3 axis = da.cross(db);
      if (axis.norm() < 1e-6) axis = da.cross(outward);  // opposite: turn towards the gap
      if (axis.norm() > 1e-12) {
        axis.normalize();
        const int like = na <= nb ? a : b;
        for (int k = 1; k < pieces; ++k) {
          const Vec3 d = rotate(da, axis, theta * double(k) / double(pieces)).normalized();
          const int c = make_(v, d, like);
          fan.push_back(c);
          ++extra_;
        }
      }
    }
    fan.push_back(b);
    return fan;
  }

  const std::vector<GrowthCurve>& curves_;
  std::vector<Vec3>& direction_;
  const std::vector<double>& meshSize_;
  const MakeBlendCurve& make_;
  const BlendOptions& options_;
  std::map<std::tuple<int, int, int>, std::vector<int>> fans_;
  int extra_ = 0;
};

// Removes repeated neighbours and spikes (x, y, x) from a closed polygon until none is left:
// a fan walked out and back (two curves around a vertex on an edge) encloses nothing.
std::vector<int> cleanPolygon(std::vector<int> p) {
  bool changed = true;
  while (changed && p.size() >= 2) {
    changed = false;
    for (size_t i = 0; i < p.size() && p.size() >= 2; ++i) {
      const size_t n = p.size(), j = (i + 1) % n;
      if (p[i] == p[j]) {
        p.erase(p.begin() + long(j));
        changed = true;
        break;
      }
      if (n >= 3 && p[i] == p[(i + 2) % n]) {
        // drop the spike tip and one copy of its base
        const size_t tip = j, other = (i + 2) % n;
        p.erase(p.begin() + long(std::max(tip, other)));
        p.erase(p.begin() + long(std::min(tip, other)));
        changed = true;
        break;
      }
    }
  }
  if (p.size() < 3) p.clear();
  return p;
}

double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// The round-off of det3 over unit vectors (at most 1 in magnitude) and of the openness
// ratios made of it: values closer than this are equal, a determinant within it of zero
// is flat (as GrowthOptions::tieTolerance ties growth directions).
constexpr double kEarRoundOff = 1e-12;

// Whether polygon p without its vertex `skip` is flat: all its directions on one great
// circle, up to kEarRoundOff (or all parallel).
bool flatWithout(const std::vector<int>& p, size_t skip, const std::vector<Vec3>& d) {
  const size_t first = skip == 0 ? 1 : 0;
  Vec3 normal = Vec3::Zero();
  for (size_t j = 0; j < p.size() && normal.isZero(); ++j) {
    if (j == skip || j == first) continue;
    const Vec3 n = d[p[first]].cross(d[p[j]]);
    if (n.norm() > kEarRoundOff) normal = n.normalized();
  }
  if (normal.isZero()) return true;
  for (size_t j = 0; j < p.size(); ++j)
    if (j != skip && std::abs(normal.dot(d[p[j]])) > kEarRoundOff) return false;
  return true;
}

}  // namespace

std::vector<std::array<int, 3>> triangulateCurvePolygon(const std::vector<int>& polygon,
                                                        const std::vector<Vec3>& d) {
  std::vector<std::array<int, 3>> out;
  std::vector<int> p = polygon;
  // The most open ear of p whose determinant exceeds `least` (and, with `keepArea`, whose
  // clipping leaves a polygon that is not flat), or -1.
  auto bestEar = [&](double least, bool keepArea) {
    const size_t n = p.size();
    int best = -1;
    double bestScore = 0;
    for (size_t i = 0; i < n; ++i) {
      const int a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
      const double o = det3(d[a], d[b], d[c]);
      if (!(o > least)) continue;
      // Only a direction inside the ear beyond round-off blocks it: one on its side (the
      // fan of a blend lies on a great circle) is inside or not by round-off alone.
      bool empty = true;
      for (size_t j = 0; j < n && empty; ++j) {
        const int x = p[j];
        if (x == a || x == b || x == c) continue;
        if (det3(d[a], d[b], d[x]) > kEarRoundOff && det3(d[b], d[c], d[x]) > kEarRoundOff &&
            det3(d[c], d[a], d[x]) > kEarRoundOff)
          empty = false;
      }
      if (!empty || (keepArea && flatWithout(p, i, d))) continue;
      // Openness: the determinant over the product of the two sides' lengths on the sphere
      // (a flat ear's counts as 0). Ears a round-off apart in it (the mirror images of a
      // symmetric vertex) are tied, and the first stays: round-off would otherwise pick,
      // and the same part in other units would get another blend.
      const double score = std::max(o, 0.0) / ((d[a] - d[b]).norm() * (d[c] - d[b]).norm() + 1e-300);
      if (best < 0 || score > bestScore + kEarRoundOff) best = int(i), bestScore = score;
    }
    return best;
  };
  while (p.size() > 3) {
    // A convex ear that leaves a polygon with area; else any convex ear; a flat one (three
    // directions on a great circle, up to round-off) only when every ear left is flat.
    // What a convex ear can leave flat is a blend fan's chain of directions on one great
    // circle, cut off by a diagonal along it: avoiding that, each direction of the chain
    // gets a triangle with a direction off the chain, and no cell of the blend is flat.
    int best = bestEar(kEarRoundOff, true);
    if (best < 0) best = bestEar(kEarRoundOff, false);
    if (best < 0) best = bestEar(-kEarRoundOff, false);
    if (best < 0) return out;
    const size_t i = size_t(best), n = p.size();
    out.push_back({p[(i + n - 1) % n], p[i], p[(i + 1) % n]});
    p.erase(p.begin() + long(i));
  }
  if (p.size() == 3) out.push_back({p[0], p[1], p[2]});
  return out;
}

BlendResult buildBlends(const mesh::Mesh& mesh, const std::vector<UseColumn>& uses,
                        const std::vector<GrowthCurve>& curves, std::vector<Vec3>& direction,
                        const MakeBlendCurve& make, const BlendOptions& options) {
  BlendResult result;
  // The column of each layered use (by triangle and side: an array, not a hash map, as this
  // runs over every wall triangle), its curve at each of its vertices, and the mean length
  // of the layered surface's edges at each vertex (h_ave of eq. 7.2).
  std::vector<int> columnOfSlot(2 * size_t(mesh.capacity(mesh::Topo::Triangle)), -1);
  auto slotOf = [](const MeshFaceUse& u) { return 2 * size_t(u.face.index) + (u.side > 0 ? 1 : 0); };
  auto columnOf = [&](const MeshFaceUse& u) { return u.face.valid() ? columnOfSlot[slotOf(u)] : -1; };
  auto curveAt = [&](int vertex, const MeshFaceUse& use) {
    const int k = columnOf(use);
    GALM_CHECK(k >= 0, "a blend asks for the curve of a face use without layers");
    const UseColumn& c = uses[size_t(k)];
    for (int i = 0; i < 3; ++i)
      if (c.vertices[size_t(i)].index == vertex) return c.curves[size_t(i)];
    GALM_CHECK(false, "a blend asks for a face use's curve at a vertex not its own");
    return -1;
  };
  std::vector<double> meshSize(size_t(mesh.capacity(mesh::Topo::Vertex)), 0.0);
  std::vector<int> edgeCount(meshSize.size(), 0);
  for (size_t k = 0; k < uses.size(); ++k) {
    const UseColumn& u = uses[k];
    columnOfSlot[slotOf(u.use)] = int(k);
    for (int i = 0; i < 3; ++i) {
      const double len = (mesh.point(u.vertices[(i + 1) % 3]) - mesh.point(u.vertices[i])).norm();
      for (Entity v : {u.vertices[i], u.vertices[(i + 1) % 3]}) {
        meshSize[v.index] += len;
        ++edgeCount[v.index];
      }
    }
  }
  for (size_t v = 0; v < meshSize.size(); ++v)
    if (edgeCount[v]) meshSize[v] /= edgeCount[v];

  Fans fans(curves, direction, meshSize, make, options);

  // Edge blends: each pair of face uses across a mesh edge once, from the smaller use. The
  // edges that need one (their two uses' curves differ) are found first, in parallel: on
  // most walls there are few or none, and the search reads the mesh only; the blends are
  // then made in order, as their extra curves are numbered in that order.
  std::vector<char> blendsEdge(3 * uses.size(), 0);
  std::vector<MeshFaceUse> across(3 * uses.size());
  parallelFor(3 * uses.size(), kBlendSearchChunk, [&](size_t slot) {
    const UseColumn& u = uses[slot / 3];
    const int i = int(slot % 3);
    const Entity a = u.vertices[i], b = u.vertices[(i + 1) % 3];
    const MeshFaceUse w = nextUseOf(mesh, b, u.use);  // runs b -> a
    const int wc = columnOf(w);
    if (wc < 0 || !(u.use < w) || uses[size_t(wc)].region != u.region) return;
    if (u.curves[i] == curveAt(a.index, w) && u.curves[(i + 1) % 3] == curveAt(b.index, w)) return;
    blendsEdge[slot] = 1;
    across[slot] = w;
  });
  for (size_t slot = 0; slot < blendsEdge.size(); ++slot) {
    if (!blendsEdge[slot]) continue;
    const UseColumn& u = uses[slot / 3];
    const int i = int(slot % 3);
    const Entity a = u.vertices[i], b = u.vertices[(i + 1) % 3];
    const MeshFaceUse w = across[slot];
    const int ua = u.curves[i], ub = u.curves[(i + 1) % 3];
    const int wa = curveAt(a.index, w), wb = curveAt(b.index, w);
    // Into the gap: away from u's third vertex, in u's plane (only for folded edges).
    const Vec3 e = (mesh.point(b) - mesh.point(a)).normalized();
    Vec3 in = mesh.point(u.vertices[(i + 2) % 3]) - mesh.point(a);
    in -= in.dot(e) * e;
    const Vec3 outward = -in.normalized();
    // The strip (u_a, w_a, w_b, u_b): fan f at a from u's curve to w's, fan h at b.
    const std::vector<int> f = fans.between(a, ua, wa, outward);
    const std::vector<int> h = fans.between(b, ub, wb, outward);
    const size_t m = f.size() - 1, n = h.size() - 1;
    size_t fi = 0, hj = 0;
    while (fi < m || hj < n) {
      // Advance along the fan that lags behind in proportion (ties: along f).
      const bool alongF =
          hj == n || (fi < m && double(fi + 1) * double(n) <= double(hj + 1) * double(m));
      CurveTriangle t;
      t.kind = ConstructKind::EdgeBlend;
      t.region = u.region;
      t.face = u.face;
      if (alongF) {
        t.curves = {f[fi], f[fi + 1], h[hj]};
        ++fi;
      } else {
        t.curves = {f[fi], h[hj + 1], h[hj]};
        ++hj;
      }
      result.triangles.push_back(t);
    }
    ++result.edgeBlends;
  }

  // Vertex blends: walk each manifold of layered uses around a vertex (nextUseOf crosses
  // the edge a use arrives at the vertex by) and close the polygon of its fans.
  // The uses at each vertex, by vertex and then use: a sorted array rather than a map of
  // lists, as most vertices (one curve) are skipped at once.
  std::vector<std::pair<int, MeshFaceUse>> usesAt;
  usesAt.reserve(3 * uses.size());
  for (const UseColumn& u : uses)
    for (Entity v : u.vertices) usesAt.emplace_back(v.index, u.use);
  parallelSort(usesAt);  // the pairs are distinct: std::sort's order
  // Each vertex's run of uses, and whether it has three curves or more (found in parallel;
  // with two, the edge blends meet along one fan).
  std::vector<size_t> runStart;
  for (size_t k = 0; k < usesAt.size(); ++k)
    if (k == 0 || usesAt[k].first != usesAt[k - 1].first) runStart.push_back(k);
  runStart.push_back(usesAt.size());
  std::vector<char> blendsVertex(runStart.size() - 1, 0);
  parallelFor(blendsVertex.size(), kBlendSearchChunk, [&](size_t r) {
    std::array<int, 3> seen{};
    int count = 0;
    for (size_t k = runStart[r]; k < runStart[r + 1] && count < 3; ++k) {
      const int c = curveAt(usesAt[k].first, usesAt[k].second);
      if (std::find(seen.begin(), seen.begin() + count, c) == seen.begin() + count) seen[size_t(count++)] = c;
    }
    blendsVertex[r] = count >= 3;
  });
  std::vector<MeshFaceUse> list;
  for (size_t r = 0; r < blendsVertex.size(); ++r) {
    if (!blendsVertex[r]) continue;
    const int vi = usesAt[runStart[r]].first;
    list.clear();
    for (size_t k = runStart[r]; k < runStart[r + 1]; ++k) list.push_back(usesAt[k].second);
    const Entity v{mesh::Topo::Vertex, vi};
    std::set<MeshFaceUse> seen;
    for (const MeshFaceUse& start : list) {
      if (seen.count(start)) continue;
      std::vector<MeshFaceUse> ring;
      MeshFaceUse cur = start;
      bool closed = false;
      const int region = uses[size_t(columnOf(start))].region;
      while (true) {
        seen.insert(cur);
        ring.push_back(cur);
        const MeshFaceUse next = nextUseOf(mesh, v, cur);
        const int nc = columnOf(next);
        if (nc < 0 || uses[size_t(nc)].region != region) break;
        if (next == start) {
          closed = true;
          break;
        }
        if (seen.count(next)) break;
        cur = next;
      }
      if (!closed) continue;  // an open run ends at faces without layers: no layers here
      std::vector<int> polygon;
      for (size_t k = 0; k < ring.size(); ++k) {
        const int a = curveAt(vi, ring[k]);
        const int b = curveAt(vi, ring[(k + 1) % ring.size()]);
        const std::vector<int> f = fans.between(v, a, b, Vec3::Zero());
        polygon.insert(polygon.end(), f.begin(), f.end() - 1);
      }
      polygon = cleanPolygon(polygon);
      if (polygon.empty()) continue;
      const auto tris = triangulateCurvePolygon(polygon, direction);
      for (const auto& c : tris) {
        CurveTriangle t;
        t.curves = c;
        t.kind = ConstructKind::VertexBlend;
        t.region = region;
        t.face = uses[size_t(columnOf(start))].face;
        result.triangles.push_back(t);
      }
      if (tris.size() + 2 != polygon.size()) result.untriangulated.push_back(v);
      ++result.vertexBlends;
    }
  }
  result.blendCurves = fans.extraCurves();
  return result;
}

}  // namespace galm::layers
