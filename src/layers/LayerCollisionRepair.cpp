#include "layers/LayerCollisionRepair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "common/Error.h"
#include "common/Memory.h"
#include "common/Parallel.h"
#include "layers/BoundaryCurves.h"
#include "layers/LayerCells.h"
#include "layers/LayerCollisions.h"

namespace galm::layers {

namespace {

using mesh::Entity;

std::string pointText(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

// A node identity for the check: mesh vertex index for base vertices, above every vertex
// index for curve nodes.
int64_t nodeIdentity(const NodeKey& k) {
  return k.curve < 0 ? int64_t(k.level) : (int64_t(1) << 40) + int64_t(k.curve) * 4096 + k.level;
}

double longestEdge(const std::array<Vec3, 3>& p) {
  return std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
}

// The faces the volume fill will see: the top of every curve triangle (by triangle index,
// inactive where it collapsed), then the triangles of model faces with a use that bounds
// a region without layers.
struct ExposedFaces {
  std::vector<CheckedTriangle> checked;
  std::vector<char> active;
  std::vector<int> faceOf;  // model face of each
  int layerTops = 0;        // entries [0, layerTops) are the tops of the curve triangles
};

// The top of curve triangle t. Layer tops keep a clearance from other faces of a share of
// their size; the model's own faces do not (a thin wall without layers is the model, not
// a collision).
CheckedTriangle topOf(const model::Model& model, const std::vector<GrowthCurve>& curves,
                      const CurveTriangle& t,
                      double clearance, bool& active) {
  const ColumnTop top = columnTop(curves, t.curves);
  active = !top.degenerate;
  CheckedTriangle c;
  bool raised = false;
  std::vector<int> touched;  // faces without layers its nodes lie on (boundary curves)
  for (int i = 0; i < 3; ++i) {
    c.points[i] = nodePointOf(curves, t.curves[i], curves[t.curves[i]].layerCount());
    c.nodes[i] = nodeIdentity(top.keys[i]);
    c.bases[i] = nodeIdentity(NodeKey{-1, curves[t.curves[i]].base.index});
    raised = raised || curves[t.curves[i]].layerCount() > 0;
    const GrowthCurve& curve = curves[t.curves[i]];
    const EntityId on = curve.classification[size_t(curve.layerCount())];
    if (curve.layerCount() > 0 && (on.dim == 2 || on.dim == 1))
      for (int f : facesAround(model, on))
        if (std::find(touched.begin(), touched.end(), f) == touched.end()) touched.push_back(f);
  }
  for (size_t f = 0; f < touched.size() && f < c.touchesFace.size(); ++f) c.touchesFace[f] = touched[f];
  // A column with no layers at all is its wall triangle: on a face between two regions the
  // other side's surface triangle is that same triangle, which is no collision.
  active = active && raised;
  c.oriented = true;  // counter-clockwise seen from the layers: the normal is the cavity's
  c.region = t.region;
  if (raised && clearance > 0) c.clearance = clearance * longestEdge(c.points);
  return c;
}

ExposedFaces exposedFaces(const mesh::Mesh& m, const model::Model& model,
                          const std::vector<GrowthCurve>& curves,
                          const std::vector<CurveTriangle>& triangles,
                          const std::set<FaceUse>& layered, double clearance) {
  ExposedFaces out;
  // The model's triangles that bound a region without layers on some side, found first, so
  // that the list is sized once (appending them to the tops copied the tops' whole array).
  std::vector<char> openFace(size_t(model.count(2)), 0);
  for (size_t f = 0; f < openFace.size(); ++f)
    for (int side : {-1, +1})
      if (model.regionOf(FaceUse{int(f), side}) && !layered.count({int(f), side})) openFace[f] = 1;
  std::vector<Entity> open;
  for (Entity t : m.entities(2)) {
    const EntityId on = m.classification(t);
    if (on.dim == 2 && on.tag < int(openFace.size()) && openFace[size_t(on.tag)]) open.push_back(t);
  }
  // The tops, then those triangles, in parallel, each into its own slot.
  const size_t tops = triangles.size();
  resizePrefaulted(out.checked, tops + open.size());
  out.active.resize(tops + open.size());
  out.faceOf.resize(tops + open.size());
  parallelFor(tops + open.size(), 2048, [&](size_t i) {
    if (i < tops) {
      bool active = false;
      out.checked[i] = topOf(model, curves, triangles[i], clearance, active);
      out.active[i] = active ? 1 : 0;
      out.faceOf[i] = triangles[i].face;
      return;
    }
    const Entity t = open[i - tops];
    CheckedTriangle& c = out.checked[i];
    const auto vs = m.vertices(t);
    for (int k = 0; k < 3; ++k) c.points[k] = m.point(vs[k]), c.nodes[k] = c.bases[k] = vs[k].index;
    c.onFace = m.classification(t).tag;
    out.active[i] = 1;
    out.faceOf[i] = c.onFace;
  });
  out.layerTops = int(tops);
  return out;
}

// A box holding every top curve triangle t can have while its curves are lowered (each
// top node moves to a lower node, or along the segment from the base to the top), grown by
// the largest clearance such a top can ask for: the longest edge between points of two of
// the curves is between two of their nodes (distance is convex along each segment).
Box3 boundOfTop(const std::vector<GrowthCurve>& curves, const CurveTriangle& t,
                double clearance) {
  const GrowthCurve* c[3] = {&curves[t.curves[0]], &curves[t.curves[1]], &curves[t.curves[2]]};
  Box3 b{c[0]->nodes.front(), c[0]->nodes.front()};
  double longest = 0;
  for (int i = 0; i < 3; ++i)
    for (const Vec3& p : c[i]->nodes) {
      b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
      for (const Vec3& q : c[(i + 1) % 3]->nodes) longest = std::max(longest, (p - q).norm());
    }
  const double grow = std::max(0.0, clearance) * longest;
  b.lo.array() -= grow;
  b.hi.array() += grow;
  return b;
}

Box3 boxOf(const std::array<Vec3, 3>& p) {
  Box3 b{p[0], p[0]};
  for (const Vec3& x : p) b.lo = b.lo.cwiseMin(x), b.hi = b.hi.cwiseMax(x);
  return b;
}

// Pairs of `a` and `b` (both sorted) without duplicates.
std::vector<std::pair<int, int>> mergePairs(const std::vector<std::pair<int, int>>& a,
                                            const std::vector<std::pair<int, int>>& b) {
  std::vector<std::pair<int, int>> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

constexpr int kMaxPairs = 100000;
// How many times the shrinking rounds a thin wall's curves get before a layer is pruned.
constexpr int kThinWallShrinkFactor = 3;

// A layer top with an angle over this, on a base without one, is lowered too: a fill tet on
// so flat a kept triangle is folded (the fill cannot change the triangle).
constexpr double kFlatTopDeg = 170.0;

double largestAngleDeg(const std::array<Vec3, 3>& p) {
  double largest = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], w = p[(i + 2) % 3] - p[i];
    const double nu = u.norm(), nw = w.norm();
    if (nu == 0 || nw == 0) return 180.0;
    largest = std::max(largest, std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0)));
  }
  return largest * 180.0 / M_PI;
}

// Whether the top of curve triangle t is flat where its base is not.
bool flatTop(const std::vector<GrowthCurve>& curves, const CurveTriangle& t,
             const CheckedTriangle& top) {
  bool raised = false;
  for (int c : t.curves) raised = raised || curves[c].layerCount() > 0;
  if (!raised || largestAngleDeg(top.points) <= kFlatTopDeg) return false;
  const std::array<Vec3, 3> base = {curves[t.curves[0]].nodes.front(),
                                    curves[t.curves[1]].nodes.front(),
                                    curves[t.curves[2]].nodes.front()};
  return largestAngleDeg(base) <= kFlatTopDeg;
}

// Two exposed faces that share an edge and meet at less than this through the cavity are
// folded: the wedge between them can only be filled with a sliver of about 180 degrees less
// this (the same margin as kFlatTopDeg).
constexpr double kFoldedTopsDeg = 180.0 - kFlatTopDeg;

// The layer tops (indices below layerTops) folded against another exposed face across an
// edge (kFoldedTopsDeg) where the faces under them are not: the fill would keep a sliver
// between them, which no repair after it can remove since both faces are kept.
std::set<int> foldedTops(const CollisionIndex& index, int layerTops,
                         const std::vector<GrowthCurve>& curves,
                         const std::vector<CurveTriangle>& triangles,
                         const std::vector<char>& active) {
  // The points under a face: a top's base points (none for a blend's, which collapses at
  // the wall), a model triangle's own.
  auto baseOf = [&](int i, CheckedTriangle& out) {
    out = index.triangle(i);
    if (i >= layerTops) return true;
    const auto& c = triangles[size_t(i)].curves;
    for (int k = 0; k < 3; ++k) out.points[size_t(k)] = curves[size_t(c[size_t(k)])].nodes.front();
    return curves[size_t(c[0])].base != curves[size_t(c[1])].base &&
           curves[size_t(c[1])].base != curves[size_t(c[2])].base &&
           curves[size_t(c[0])].base != curves[size_t(c[2])].base;
  };
  std::set<int> out;
  const auto face = [&](int i) -> const CheckedTriangle& { return index.triangle(i); };
  for (const auto& [a, b] : foldedFacePairs(index.size(), face, active, kFoldedTopsDeg)) {
    if (a >= layerTops && b >= layerTops) continue;  // the model's own faces
    // Where the wall folds there too (a knife edge of the model), the tops follow it.
    std::array<CheckedTriangle, 2> base;
    if (baseOf(a, base[0]) && baseOf(b, base[1])) {
      std::vector<char> both(2, 1);
      base[0].nodes = index.triangle(a).nodes, base[1].nodes = index.triangle(b).nodes;
      if (!foldedFacePairs(2, [&](int k) -> const CheckedTriangle& { return base[size_t(k)]; }, both,
                           kFoldedTopsDeg).empty())
        continue;
    }
    if (a < layerTops) out.insert(a);
    if (b < layerTops) out.insert(b);
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> foldedFacePairs(int count,
                                                 const std::function<const CheckedTriangle&(int)>& face,
                                                 const std::vector<char>& active, double maxDeg) {
  struct Side {
    std::pair<int64_t, int64_t> edge;
    int face, corner;  // the face and its corner off the edge
  };
  std::vector<Side> sides;
  for (int i = 0; i < count; ++i) {
    if (!active[size_t(i)]) continue;
    const CheckedTriangle& t = face(i);
    for (int k = 0; k < 3; ++k) {
      const int64_t a = t.nodes[size_t((k + 1) % 3)], b = t.nodes[size_t((k + 2) % 3)];
      sides.push_back({{std::min(a, b), std::max(a, b)}, i, k});
    }
  }
  // The keys are distinct, so the parallel sort gives std::sort's order.
  parallelSort(sides, [](const Side& x, const Side& y) {
    return std::tie(x.edge, x.face, x.corner) < std::tie(y.edge, y.face, y.corner);
  });
  // The edges' groups in parallel chunks (a chunk takes the groups that start in it); the
  // pairs are sorted at the end, so the chunks' order does not matter.
  constexpr size_t kSidesPerChunk = 16384;
  std::vector<std::vector<std::pair<int, int>>> outOfChunk((sides.size() + kSidesPerChunk - 1) / kSidesPerChunk);
  parallelChunks(sides.size(), kSidesPerChunk, [&](size_t chunkBegin, size_t chunkEnd) {
    std::vector<std::pair<int, int>>& out = outOfChunk[chunkBegin / kSidesPerChunk];
    size_t k = chunkBegin;
    while (k > 0 && k < chunkEnd && sides[k].edge == sides[k - 1].edge) ++k;
    while (k < chunkEnd) {
      size_t end = k + 1;
      while (end < sides.size() && sides[end].edge == sides[k].edge) ++end;
      for (size_t a = k; a < end && end - k > 1; ++a) {
        const Side& x = sides[a];
        const CheckedTriangle& t = face(x.face);
        const Vec3 &p = t.points[size_t((x.corner + 1) % 3)], &q = t.points[size_t((x.corner + 2) % 3)];
        const Vec3 e = (q - p).normalized();
        Vec3 u = t.points[size_t(x.corner)] - p;
        Vec3 n = (t.points[1] - t.points[0]).cross(t.points[2] - t.points[0]);
        u -= u.dot(e) * e;
        n -= n.dot(e) * e;
        if (!(u.norm() > 0) || !(n.norm() > 0)) continue;
        u.normalize(), n.normalize();
        double nearest = 360.0;
        int next = -1;
        for (size_t b = k; b < end; ++b) {
          if (sides[b].face == x.face) continue;
          Vec3 w = face(sides[b].face).points[size_t(sides[b].corner)] - p;
          w -= w.dot(e) * e;
          if (!(w.norm() > 0)) continue;
          double turn = std::atan2(w.dot(n), w.dot(u)) * 180.0 / M_PI;
          if (turn <= 0) turn += 360.0;
          if (turn < nearest) nearest = turn, next = sides[b].face;
        }
        if (next >= 0 && nearest < maxDeg) out.emplace_back(x.face, next);
      }
      k = end;
    }
  });
  std::vector<std::pair<int, int>> out;
  for (const auto& pairs : outOfChunk) out.insert(out.end(), pairs.begin(), pairs.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool anyCollisions(const mesh::Mesh& m, const model::Model& model,
                   const std::vector<GrowthCurve>& curves,
                   const std::vector<CurveTriangle>& triangles, const std::set<FaceUse>& layered,
                   double clearance) {
  const ExposedFaces faces = exposedFaces(m, model, curves, triangles, layered, clearance);
  std::vector<CheckedTriangle> list;
  std::vector<char> top;
  for (size_t i = 0; i < faces.checked.size(); ++i)
    if (faces.active[i]) list.push_back(faces.checked[i]), top.push_back(int(i) < faces.layerTops);
  // As repairCollisions: pairs of two surface triangles are not the layers' collisions.
  for (const auto& [i, j] : findIntersectingTriangles(list, kMaxPairs))
    if (top[size_t(i)] || top[size_t(j)]) return true;
  return false;
}

CollisionRepairStats repairCollisions(const mesh::Mesh& m, const model::Model& model,
                                      std::vector<GrowthCurve>& curves,
                                      const std::vector<CurveTriangle>& triangles,
                                      const LayeredTriangles& topo,
                                      const std::set<FaceUse>& layered,
                                      const RepairOptions& repair, double clearance) {
  CollisionRepairStats stats;
  ExposedFaces faces = exposedFaces(m, model, curves, triangles, layered, clearance);
  std::vector<Box3> bounds(faces.checked.size());
  parallelFor(faces.checked.size(), 2048, [&](size_t i) {
    bounds[i] = int(i) < faces.layerTops ? boundOfTop(curves, triangles[i], clearance) : boxOf(faces.checked[i].points);
  });
  const std::vector<int> faceOf = faces.faceOf;
  const int layerTops = faces.layerTops;
  stats.checkedFaces = int(faces.checked.size());
  std::vector<char> activeNow = faces.active;  // as in the index, kept up to date likewise
  CollisionIndex index(std::move(faces.checked), bounds, std::move(faces.active));
  // Pairs of two triangles of the surface mesh are the surface mesher's and the volume
  // fill's business (TetGen merges the duplicate nodes of a seam and reports real
  // crossings): the layers collide where a layer top is involved.
  auto withTops = [layerTops](std::vector<std::pair<int, int>> p) {
    p.erase(std::remove_if(p.begin(), p.end(), [layerTops](const std::pair<int, int>& q) {
              return q.first >= layerTops && q.second >= layerTops;
            }),
            p.end());
    return p;
  };
  std::vector<std::pair<int, int>> pairs = withTops(index.all(kMaxPairs));
  stats.firstPairs = int(pairs.size());
  std::set<int> flat;  // the flat tops, kept up to date as tops move, and the folded ones
  {
    std::vector<char> isFlat(size_t(layerTops), 0);
    parallelFor(size_t(layerTops), 2048, [&](size_t i) {
      const ColumnTop top = columnTop(curves, triangles[i].curves);
      isFlat[i] = !top.degenerate && flatTop(curves, triangles[i], index.triangle(int(i)));
    });
    for (int i = 0; i < layerTops; ++i)
      if (isFlat[size_t(i)]) flat.insert(flat.end(), i);
  }
  stats.flatTops = int(flat.size());
  for (int i : foldedTops(index, layerTops, curves, triangles, activeNow)) flat.insert(i);
  stats.foldedTops = int(flat.size()) - stats.flatTops;

  std::set<int> changed;
  std::vector<int> countBefore(curves.size());
  std::vector<Vec3> topBefore(curves.size());
  const int shrinkRounds = repair.shrinking.attempts;
  for (int round = 0;; ++round) {
    if (pairs.empty() && flat.empty()) {
      if (round == 0) break;         // nothing to repair
      // The global pass: what the local checks missed. Folds are found only here: a fold is
      // a pair of faces, which the moves of one round can make and unmake elsewhere.
      pairs = withTops(index.all(kMaxPairs));
      flat = foldedTops(index, layerTops, curves, triangles, activeNow);
      stats.foldedTops += int(flat.size());
      if (pairs.empty() && flat.empty()) break;
    }
    ++stats.rounds;
    std::set<int> seeds;
    for (const auto& [i, j] : pairs)
      for (int k : {i, j})
        if (k < layerTops)
          for (int c : triangles[k].curves)
            if (curves[c].layerCount() > 0) seeds.insert(c);
    for (int k : flat)
      for (int c : triangles[k].curves)
        if (curves[c].layerCount() > 0) seeds.insert(c);
    if (seeds.empty()) {
      const auto [i, j] = pairs.front();
      const CheckedTriangle& t = index.triangle(i);
      throwMeshing("layers: model faces " + std::to_string(faceOf[i]) + " and " +
                   std::to_string(faceOf[j]) + " intersect near " +
                   pointText((t.points[0] + t.points[1] + t.points[2]) / 3.0) + " (" +
                   std::to_string(pairs.size()) +
                   " pairs of their triangles): the surface mesh crosses itself");
    }
    for (size_t c = 0; c < curves.size(); ++c)
      countBefore[c] = curves[c].layerCount(), topBefore[c] = curves[c].nodes.back();
    const std::vector<int> list(seeds.begin(), seeds.end());
    bool lowered = false;
    // A thin wall's stack is the elements across the wall: pruning a layer loses one, so
    // its curves are shrunk for longer first.
    const bool thinWalls = std::all_of(list.begin(), list.end(), [&](int c) { return curves[c].layers.gapShare > 0; });
    if (round < (thinWalls ? kThinWallShrinkFactor : 1) * shrinkRounds) {
      // Keep the first layer where it fits: thin the upper layers (then drop some).
      ShrinkOptions thinning = repair.shrinking;
      thinning.thinUpperLayers = true;
      lowered = shrinkWithGradation(curves, topo, list, thinning) > 0;
    }
    if (!lowered) {
      // Shrinking is exhausted: prune the top layer of the curves involved (6.5's rule
      // keeps their neighbours within one level).
      for (int c : list) truncateGrowthCurve(curves[c], curves[c].layerCount() - 1);
      pruneAround(curves, topo, list, repair.pruning, repair.prism);
    }
    // The local queue: the tops over the curves that moved are checked again, against
    // every face their bounds reach; pairs between faces that did not move stay.
    std::set<int> movedSet;
    for (size_t c = 0; c < curves.size(); ++c)
      if (curves[c].layerCount() != countBefore[c] || curves[c].nodes.back() != topBefore[c]) {
        changed.insert(int(c));
        movedSet.insert(topo.trianglesOf[c].begin(), topo.trianglesOf[c].end());
      }
    const std::vector<int> moved(movedSet.begin(), movedSet.end());
    for (int i : moved) {
      bool active = false;
      const CheckedTriangle top = topOf(model, curves, triangles[i], clearance, active);
      index.update(i, top, active);
      activeNow[size_t(i)] = active;
      if (active && flatTop(curves, triangles[i], top))
        flat.insert(i);
      else
        flat.erase(i);
    }
    std::vector<std::pair<int, int>> kept;
    for (const auto& p : pairs)
      if (!movedSet.count(p.first) && !movedSet.count(p.second)) kept.push_back(p);
    pairs = mergePairs(kept, withTops(index.around(moved, kMaxPairs)));
    stats.recheckedFaces += int(moved.size());
  }
  stats.changedCurves = int(changed.size());
  return stats;
}

}  // namespace galm::layers
