#include "layers/GrowthCurveRepair.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "common/Parallel.h"
#include "layers/GrowthDirection.h"
#include "layers/LayerCells.h"
#include "common/Error.h"

namespace galm::layers {
namespace {

using Curves = std::vector<GrowthCurve>;

// Per triangle, per layer: 1 if the prism is valid.
using StackStatus = std::vector<char>;

StackStatus stackStatus(const Curves& curves, const std::array<int, 3>& t,
                        const PrismCheckOptions& prism) {
  const int n = cellCount(curves, t);
  StackStatus status(size_t(std::max(n, 0)), 1);
  for (int k = 0; k < n; ++k) status[k] = checkCell(curves, t, k, prism).valid ? 1 : 0;
  return status;
}

// Triangles per parallel chunk of the validity sweeps.
constexpr size_t kCheckChunk = 2048;
// Triangles per parallel chunk of a shrink attempt's acceptance check: a few hundred at
// most, each a stack of cell checks.
constexpr size_t kAcceptanceChunk = 8;

// The status of every triangle's stack, checked in parallel (each triangle's own slot).
std::vector<StackStatus> allStatuses(const Curves& curves, const LayeredTriangles& topo,
                                     const PrismCheckOptions& prism) {
  std::vector<StackStatus> status(topo.triangles.size());
  parallelFor(status.size(), kCheckChunk,
              [&](size_t t) { status[t] = stackStatus(curves, topo.triangles[t], prism); });
  return status;
}

bool allValid(const StackStatus& s) {
  return std::all_of(s.begin(), s.end(), [](char v) { return v != 0; });
}

int countInvalid(const Curves& curves, const LayeredTriangles& topo,
                 const PrismCheckOptions& prism) {
  return int(invalidPrisms(curves, topo, prism).size());
}

// A curve the shrinking may lower: straight interior, with layers. A boundary growth
// curve (5.6) is not shrunk (6.4.2 would lower it along its face): where its cells are
// invalid, pruning takes its top layers instead, which keeps its first height, the one a
// junction with a symmetry plane or an inlet is meshed for.
bool movable(const GrowthCurve& c) { return c.isInterior() && c.layerCount() > 0; }

// A boundary curve on a model face (5.6; not one along a model edge, which must follow
// the edge), with layers.
bool onFaceCurve(const GrowthCurve& c) {
  return c.isBoundary() && c.layerCount() > 0 && c.classification[1].dim == 2;
}

// A curve the smoothing may turn: an interior curve, or a boundary curve on a face (6.3.2:
// turned by its neighbours on the same face alone, so that it stays on the face; the
// caller puts its nodes onto the curved face afterwards).
bool smoothable(const GrowthCurve& c) {
  return (c.isInterior() && c.layerCount() > 0) || onFaceCurve(c);
}

// Whether curve j may pull curve i's direction: any neighbour with layers for an interior
// curve, only boundary neighbours on the same model face for a boundary one.
bool pulls(const GrowthCurve& i, const GrowthCurve& j) {
  if (j.layerCount() == 0) return false;  // no direction to contribute
  if (!i.isBoundary()) return true;
  return onFaceCurve(j) && j.classification[1] == i.classification[1];
}

// Scales a straight curve's heights by s about its base (nodes and layer stack), so that
// node k stays on the same ray at s times its distance.
void scaleCurve(GrowthCurve& c, double s) {
  const Vec3 base = c.nodes.front();
  for (size_t k = 1; k < c.nodes.size(); ++k) c.nodes[k] = base + s * (c.nodes[k] - base);
  c.layers.first *= s;
  c.layers.total *= s;
  for (double& t : c.layers.thickness) t *= s;
}

// Lowers curve c to s times its height, by the way the options ask for.
void lowerCurve(GrowthCurve& c, double s, const ShrinkOptions& o) {
  if (o.thinUpperLayers)
    thinGrowthCurve(c, s * curveHeight(c));
  else
    scaleCurve(c, s);
}

// Thinnest layer of a curve, from its nodes (the stack may have been edited by a caller).
double thinnestLayer(const GrowthCurve& c) {
  double thinnest = INFINITY;
  for (size_t k = 1; k < c.nodes.size(); ++k)
    thinnest = std::min(thinnest, (c.nodes[k] - c.nodes[k - 1]).norm());
  return thinnest;
}

// Smallest scale the minimum layer thickness and minimum total height allow.
double smallestScale(const GrowthCurve& c, const ShrinkOptions& o) {
  const double thin = thinnestLayer(c), total = curveHeight(c);
  double s = 0;
  if (thin > 0) s = std::max(s, o.minLayerThickness / thin);
  if (total > 0) s = std::max(s, o.minTotalHeight / total);
  return s;
}

// Remembers each curve's state the first time a candidate change touches it.
struct Snapshot {
  std::map<int, GrowthCurve> saved;
  void keep(const Curves& curves, int i) {
    if (!saved.count(i)) saved.emplace(i, curves[i]);
  }
  void restore(Curves& curves) const {
    for (const auto& [i, c] : saved) curves[i] = c;
  }
};

// Recursive neighbour gradation (6.4.1, Fig. 6.6c): from every curve in `queue`, an
// adjacent curve higher than gradationBound is lowered to it, and recursed from. Heights
// only decrease and each bound is T + const, so the recursion ends; `graded` gets the
// curves lowered here.
void gradeNeighbours(Curves& curves, const LayeredTriangles& topo, std::deque<int> queue,
                     const ShrinkOptions& o, Snapshot& snap, std::set<int>& graded) {
  const double tanMax = std::tan(o.maxGradationAngleDeg * std::numbers::pi / 180.0);
  int guard = 0;
  const int guardMax = 64 * int(curves.size()) + 64;
  while (!queue.empty() && guard++ < guardMax) {
    const int i = queue.front();
    queue.pop_front();
    const double bound = curveHeight(curves[i]) + tanMax * rmsEdgeLength(curves, topo, i);
    for (int j : topo.adjacent[i]) {
      GrowthCurve& cj = curves[j];
      if (!movable(cj)) continue;
      const double tj = curveHeight(cj);
      if (tj <= bound * (1 + 1e-12)) continue;
      const double s = std::max(bound / tj, smallestScale(cj, o));
      if (s >= 1.0) continue;  // already at the minimum height: cannot follow
      snap.keep(curves, j);
      lowerCurve(cj, s, o);
      graded.insert(j);
      queue.push_back(j);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------

LayeredTriangles makeLayeredTriangles(int curveCount, std::vector<std::array<int, 3>> triangles,
                                      std::vector<std::vector<Vec3>> faceNormals) {
  if (curveCount < 0) throw Error(ErrorKind::Internal, "repair: negative curve count");
  if (!faceNormals.empty() && int(faceNormals.size()) != curveCount)
    throw Error(ErrorKind::Internal, "repair: need one face-normal list per growth curve");
  LayeredTriangles topo;
  topo.faceNormals = std::move(faceNormals);
  topo.faceNormals.resize(size_t(curveCount));
  topo.adjacent.resize(size_t(curveCount));
  topo.trianglesOf.resize(size_t(curveCount));
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    for (int c : tri)
      if (c < 0 || c >= curveCount)
        throw Error(ErrorKind::Internal, "repair: triangle " + std::to_string(t) +
                                    " names curve " + std::to_string(c) + " out of range");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw Error(ErrorKind::Internal, "repair: triangle " + std::to_string(t) +
                                  " repeats a growth curve");
    for (int a = 0; a < 3; ++a) topo.trianglesOf[tri[a]].push_back(int(t));
  }
  // Each curve's neighbours, sorted and once each, from its own triangles (per curve, not a
  // set per curve filled triangle by triangle: a set's nodes were most of this).
  parallelFor(size_t(curveCount), 4096, [&](size_t c) {
    std::vector<int>& out = topo.adjacent[c];
    for (const int t : topo.trianglesOf[c])
      for (const int d : triangles[size_t(t)])
        if (d != int(c)) out.push_back(d);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  });
  topo.triangles = std::move(triangles);
  return topo;
}

std::array<Vec3, 6> prismPoints(const Curves& curves, const std::array<int, 3>& t, int layer) {
  std::array<Vec3, 6> p;
  for (int a = 0; a < 3; ++a) {
    p[a] = nodePointOf(curves, t[a], layer);
    p[a + 3] = nodePointOf(curves, t[a], layer + 1);
  }
  return p;
}

int prismCount(const Curves& curves, const std::array<int, 3>& t) {
  return cellCount(curves, t);
}

std::vector<PrismRef> invalidPrisms(const Curves& curves, const LayeredTriangles& topo,
                                    const PrismCheckOptions& prism) {
  std::vector<PrismRef> out;
  const std::vector<StackStatus> status = allStatuses(curves, topo, prism);
  for (size_t t = 0; t < status.size(); ++t)
    for (size_t k = 0; k < status[t].size(); ++k)
      if (!status[t][k]) out.push_back({int(t), int(k)});
  return out;
}

double curveHeight(const GrowthCurve& c) {
  return c.nodes.size() < 2 ? 0.0 : (c.nodes.back() - c.nodes.front()).norm();
}

double rmsEdgeLength(const Curves& curves, const LayeredTriangles& topo, int curve) {
  const auto& adj = topo.adjacent[curve];
  if (adj.empty()) return 0.0;
  double sum = 0;
  for (int j : adj) sum += (curves[j].nodes.front() - curves[curve].nodes.front()).squaredNorm();
  return std::sqrt(sum / double(adj.size()));
}

double gradationBound(const Curves& curves, const LayeredTriangles& topo, int curve,
                      double maxAngleDeg) {
  return curveHeight(curves[curve]) +
         std::tan(maxAngleDeg * std::numbers::pi / 180.0) * rmsEdgeLength(curves, topo, curve);
}

// ---------------------------------------------------------------------------------------

SmoothingStats smoothGrowthCurves(Curves& curves, const LayeredTriangles& topo,
                                  const SmoothingOptions& o, const PrismCheckOptions& prism) {
  SmoothingStats stats;
  stats.invalidBefore = countInvalid(curves, topo, prism);
  stats.invalidAfter = stats.invalidBefore;
  // The curves to smooth: all, or those of invalid prisms grown by `rings` rings.
  std::vector<char> inRegion(curves.size(), o.onlyNearInvalid ? 0 : 1);
  if (o.onlyNearInvalid) {
    std::vector<int> front;
    for (const PrismRef& p : invalidPrisms(curves, topo, prism))
      for (int c : topo.triangles[p.triangle])
        if (!inRegion[c]) inRegion[c] = 1, front.push_back(c);
    for (int r = 0; r < o.rings; ++r) {
      std::vector<int> next;
      for (int c : front)
        for (int j : topo.adjacent[c])
          if (!inRegion[j]) inRegion[j] = 1, next.push_back(j);
      front.swap(next);
    }
  }
  std::vector<int> region;
  for (size_t c = 0; c < curves.size(); ++c)
    if (inRegion[c] && smoothable(curves[c])) region.push_back(int(c));
  if (region.empty() || (o.onlyNearInvalid && stats.invalidBefore == 0)) return stats;

  Snapshot snap;
  for (int c : region) snap.keep(curves, c);
  for (int pass = 0; pass < o.passes; ++pass) {
    // Jacobi: every new direction from the spans of the previous pass.
    std::vector<std::pair<int, Vec3>> moves;
    for (int i : region) {
      const Vec3 base = curves[i].nodes.front();
      Vec3 sum = Vec3::Zero();
      double weights = 0;
      for (int j : topo.adjacent[i]) {
        if (!pulls(curves[i], curves[j])) continue;
        const double w = (curves[j].nodes.front() - base).norm();  // |e| of 6.3.1 (3b)
        sum += w * curves[j].span();
        weights += w;
      }
      if (weights <= 0) continue;
      // A boundary curve's neighbours on its face form a chain along the junction, on
      // which the undamped average of 6.3.1 swings back and forth between passes: it keeps
      // its own direction with the neighbours' mean weight. So does a curve of a fan (a
      // blend, or several face-use subsets at one vertex): the curves at its own base pull
      // with weight |e| = 0, so two curves of a fan with the same neighbours elsewhere
      // would otherwise turn to the same direction, and their nodes coincide.
      bool fan = false;
      for (int j : topo.adjacent[i]) fan = fan || curves[j].nodes.front() == base;
      if (curves[i].isBoundary() || fan) {
        int n = 0;
        for (int j : topo.adjacent[i]) n += pulls(curves[i], curves[j]) && curves[j].nodes.front() != base ? 1 : 0;
        if (n == 0) continue;
        sum += (weights / n) * curves[i].span();
        weights += weights / n;
      }
      const Vec3 ave = sum / weights;
      const double len = ave.norm();
      if (!(len > 0) || !std::isfinite(len)) continue;
      const Vec3 d = ave / len;
      // Step 4: a direction some face use cannot see is discarded.
      if (!(minDotWith(d, topo.faceNormals[i]) > o.minVisibility)) continue;
      if (d == curves[i].span().normalized()) continue;
      moves.emplace_back(i, d);
    }
    if (moves.empty()) break;
    ++stats.passesRun;
    for (const auto& [i, d] : moves) {
      // Step 5: rotate every node about the base onto the new direction.
      GrowthCurve& c = curves[i];
      const Vec3 base = c.nodes.front();
      for (size_t k = 1; k < c.nodes.size(); ++k)
        c.nodes[k] = base + (c.nodes[k] - base).norm() * d;
    }
  }
  stats.invalidAfter = countInvalid(curves, topo, prism);
  if (o.keepOnlyIfImproved && stats.invalidAfter >= stats.invalidBefore) {
    snap.restore(curves);
    stats.reverted = stats.passesRun > 0;
    stats.invalidAfter = stats.invalidBefore;
    return stats;
  }
  for (const auto& [i, old] : snap.saved)
    if (old.nodes != curves[i].nodes) ++stats.smoothedCurves;
  return stats;
}

// ---------------------------------------------------------------------------------------

ShrinkStats shrinkGrowthCurves(Curves& curves, const LayeredTriangles& topo,
                               const ShrinkOptions& o, const PrismCheckOptions& prism) {
  ShrinkStats stats;
  std::vector<StackStatus> status = allStatuses(curves, topo, prism);
  auto invalidCount = [&] {
    int n = 0;
    for (const auto& s : status) n += int(std::count(s.begin(), s.end(), 0));
    return n;
  };
  stats.invalidBefore = invalidCount();
  std::set<int> shrunk, graded, members;

  for (int pass = 0; pass < o.passes && invalidCount() > 0; ++pass) {
    ++stats.passesRun;
    int fixedThisPass = 0;
    for (size_t t = 0; t < topo.triangles.size(); ++t) {
      if (allValid(status[t])) continue;  // valid, or fixed by an earlier triangle
      const auto& tri = topo.triangles[t];
      std::vector<int> cand;
      for (int c : tri)
        if (movable(curves[c])) cand.push_back(c);
      // Subsets in the thesis' order: each curve, then pairs, then all three.
      std::vector<std::vector<int>> subsets;
      for (int c : cand) subsets.push_back({c});
      if (cand.size() >= 2)
        for (size_t a = 0; a < cand.size(); ++a)
          for (size_t b = a + 1; b < cand.size(); ++b) subsets.push_back({cand[a], cand[b]});
      if (cand.size() == 3) subsets.push_back(cand);

      bool fixed = false;
      // With keepFirstLayer, each attempt's height is first reached by thinning the upper
      // layers (the first height and the count kept), then by scaling every layer (6.4.1):
      // never lower than scaling alone would go, and the first layer kept where that works.
      // Thinning leaves the first cell as it is: no use where that cell is the invalid one.
      const bool thinning = o.keepFirstLayer && !status[t].empty() && status[t][0];
      for (const auto& subset : subsets) {
        double floor = 0;
        for (int c : subset) floor = std::max(floor, smallestScale(curves[c], o));
        double s = 1.0;
        for (int a = 1; a <= o.attempts && !fixed; ++a) {
          s *= o.factor;
          if (s < floor) break;  // the next attempts are lower still
          for (int mode = thinning ? 0 : 1; mode < 2 && !fixed; ++mode) {
            ShrinkOptions how = o;
            how.thinUpperLayers = mode == 0 || o.thinUpperLayers;
            Snapshot snap;
            std::set<int> gradedHere;
            bool countKept = true;
            for (int c : subset) {
              snap.keep(curves, c);  // failed attempts were restored: s is from the start
              if (mode == 0) {
                const int count = curves[c].layerCount();
                thinGrowthCurve(curves[c], s * curveHeight(curves[c]));
                countKept = countKept && curves[c].layerCount() == count;
              } else {
                scaleCurve(curves[c], s);
              }
            }
            if (!countKept) {  // thinning would drop layers: scaling only
              snap.restore(curves);
              continue;
            }
            gradeNeighbours(curves, topo, std::deque<int>(subset.begin(), subset.end()), how,
                            snap, gradedHere);
            // Acceptance: this stack valid, and no previously valid prism made invalid.
            std::set<int> touchedSet;
            for (const auto& [c, old] : snap.saved)
              touchedSet.insert(topo.trianglesOf[c].begin(), topo.trianglesOf[c].end());
            // The touched stacks checked in parallel (the curves are not changed meanwhile);
            // the first failure stops the others from starting. Whether the attempt is
            // accepted does not depend on which stack failed first.
            const std::vector<int> touched(touchedSet.begin(), touchedSet.end());
            std::vector<StackStatus> fresh(touched.size());
            std::atomic<bool> failed{false};
            parallelFor(touched.size(), kAcceptanceChunk, [&](size_t i) {
              if (failed.load(std::memory_order_relaxed)) return;
              const int u = touched[i];
              StackStatus now = stackStatus(curves, topo.triangles[size_t(u)], prism);
              bool good = !(u == int(t) && !allValid(now));
              for (size_t k = 0; k < now.size() && good; ++k)
                if (status[size_t(u)][k] && !now[k]) good = false;
              if (!good) failed.store(true, std::memory_order_relaxed);
              fresh[i] = std::move(now);
            });
            if (failed.load()) {
              snap.restore(curves);
              continue;
            }
            for (size_t i = 0; i < touched.size(); ++i) status[size_t(touched[i])] = std::move(fresh[i]);
            for (const auto& [c, old] : snap.saved) shrunk.insert(c);
            for (int c : gradedHere) graded.insert(c);
            members.insert(subset.begin(), subset.end());
            fixed = true;
          }
        }
        if (fixed) break;
      }
      if (fixed) ++fixedThisPass;
    }
    stats.fixedTriangles += fixedThisPass;
    if (fixedThisPass == 0) break;  // no improvement: further passes would repeat this one
  }
  stats.invalidAfter = invalidCount();
  stats.shrunkCurves = int(shrunk.size());
  // Lowered only by the gradation: never a member of an accepted subset.
  for (int c : graded)
    if (!members.count(c)) ++stats.gradedCurves;
  return stats;
}

int shrinkWithGradation(Curves& curves, const LayeredTriangles& topo,
                        const std::vector<int>& seeds, const ShrinkOptions& o) {
  Snapshot snap;
  std::set<int> changed;
  std::deque<int> queue;
  for (int c : seeds) {
    GrowthCurve& curve = curves[c];
    if (!movable(curve)) continue;
    const double s = std::max(o.factor, smallestScale(curve, o));
    if (s >= 1.0) continue;  // at its minimum height already
    snap.keep(curves, c);
    lowerCurve(curve, s, o);
    changed.insert(c);
    queue.push_back(c);
  }
  gradeNeighbours(curves, topo, queue, o, snap, changed);
  return int(changed.size());
}

// ---------------------------------------------------------------------------------------

void truncateGrowthCurve(GrowthCurve& c, int layers) {
  layers = std::max(0, layers);
  if (layers >= c.layerCount()) return;
  c.nodes.resize(size_t(layers) + 1);
  if (c.classification.size() > c.nodes.size()) c.classification.resize(c.nodes.size());
  attrib::LayerStack& s = c.layers;
  if (int(s.thickness.size()) > layers) s.thickness.resize(size_t(layers));
  s.count = layers;
  s.total = 0;
  for (double t : s.thickness) s.total += t;
  if (layers == 0) s.first = 0;
}

namespace {

// Recursive neighbour pruning (Fig. 6.8c): every curve adjacent to one in `queue` keeps at
// most `diff` layers more than it; `cut` gets the curves cut here.
double slopeOf(const PruneOptions& o) {
  return o.maxSlopeDeg > 0 ? std::tan(std::min(o.maxSlopeDeg, 89.0) * std::numbers::pi / 180.0) : 0.0;
}

// The neighbour rule of pruning: a curve next to pruned curve i keeps at most `diff` more
// layers than i, or (slope > 0, and the curve allowed it by `steep`) every layer whose top
// lies below i's top plus slope times their distance, whichever is more.
void pruneNeighbours(Curves& curves, const LayeredTriangles& topo, std::deque<int> queue,
                     int diff, double slope, const std::vector<char>* steep, std::set<int>& cut) {
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    for (int j : topo.adjacent[i]) {
      int limit = curves[i].layerCount() + diff;
      if (slope > 0 && !(steep && !(*steep)[size_t(j)])) {
        const double below = curveHeight(curves[i]) +
                             slope * (curves[j].nodes.front() - curves[i].nodes.front()).norm();
        int fits = 0;
        while (fits < curves[j].layerCount() &&
               (curves[j].nodes[size_t(fits) + 1] - curves[j].nodes.front()).norm() <= below)
          ++fits;
        limit = std::max(limit, fits);
      }
      if (curves[j].layerCount() > limit) {
        truncateGrowthCurve(curves[j], limit);
        cut.insert(j);
        queue.push_back(j);
      }
    }
  }
}

// The invalid prisms of the triangles of `changed` curves, by triangle then layer.
std::vector<PrismRef> invalidPrismsAround(const Curves& curves, const LayeredTriangles& topo,
                                          const std::set<int>& changed,
                                          const PrismCheckOptions& prism) {
  std::set<int> triangles;
  for (int c : changed) triangles.insert(topo.trianglesOf[c].begin(), topo.trianglesOf[c].end());
  std::vector<PrismRef> out;
  for (int t : triangles) {
    const StackStatus s = stackStatus(curves, topo.triangles[t], prism);
    for (size_t k = 0; k < s.size(); ++k)
      if (!s[k]) out.push_back({t, int(k)});
  }
  return out;
}

// Pruning from the invalid prisms `bad`; each round re-checks only the triangles of the
// curves it cut (a triangle none of whose curves changed keeps its status).
void pruneFrom(Curves& curves, const LayeredTriangles& topo, std::vector<PrismRef> bad,
               int diff, double slope, const std::vector<char>* steep,
               const PrismCheckOptions& prism) {
  // Each round removes at least one layer (an invalid cell l has a curve with more than l
  // layers), so it ends.
  while (!bad.empty()) {
    std::deque<int> queue;
    std::set<int> cut;
    int lastTriangle = -1;
    for (const PrismRef& p : bad) {
      if (p.triangle == lastTriangle) continue;  // the lowest invalid layer decides
      lastTriangle = p.triangle;
      for (int c : topo.triangles[p.triangle])
        if (curves[c].layerCount() > p.layer) {
          truncateGrowthCurve(curves[c], p.layer);
          queue.push_back(c);
          cut.insert(c);
        }
    }
    // A cell above a cut is now a transition whose cut curves stay at their new tops; it is
    // checked again in the next round.
    pruneNeighbours(curves, topo, queue, diff, slope, steep, cut);
    bad = invalidPrismsAround(curves, topo, cut, prism);
  }
}

PruneStats pruneStats(const Curves& curves, const std::vector<int>& before, int invalidBefore) {
  PruneStats stats;
  stats.invalidBefore = invalidBefore;
  for (size_t c = 0; c < curves.size(); ++c) {
    const int removed = before[c] - curves[c].layerCount();
    if (removed > 0) ++stats.prunedCurves, stats.removedLayers += removed;
    if (curves[c].layerCount() == 0) ++stats.zeroLayerCurves;
  }
  stats.invalidAfter = 0;
  return stats;
}

}  // namespace

PruneStats pruneGrowthCurves(Curves& curves, const LayeredTriangles& topo,
                             const PruneOptions& o, const PrismCheckOptions& prism) {
  std::vector<int> before(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) before[c] = curves[c].layerCount();
  std::vector<PrismRef> bad = invalidPrisms(curves, topo, prism);
  const int invalidBefore = int(bad.size());
  pruneFrom(curves, topo, std::move(bad), std::max(0, o.maxLevelDifference), slopeOf(o),
            o.slopeAllowed, prism);
  return pruneStats(curves, before, invalidBefore);
}

PruneStats pruneAround(Curves& curves, const LayeredTriangles& topo, const std::vector<int>& cut,
                       const PruneOptions& o, const PrismCheckOptions& prism) {
  std::vector<int> before(curves.size());
  for (size_t c = 0; c < curves.size(); ++c) before[c] = curves[c].layerCount();
  const int diff = std::max(0, o.maxLevelDifference);
  std::set<int> changed(cut.begin(), cut.end());
  pruneNeighbours(curves, topo, std::deque<int>(cut.begin(), cut.end()), diff, slopeOf(o),
                  o.slopeAllowed, changed);
  std::vector<PrismRef> bad = invalidPrismsAround(curves, topo, changed, prism);
  const int invalidBefore = int(bad.size());
  pruneFrom(curves, topo, std::move(bad), diff, slopeOf(o), o.slopeAllowed, prism);
  return pruneStats(curves, before, invalidBefore);
}

// ---------------------------------------------------------------------------------------

RepairStats repairGrowthCurves(Curves& curves, const LayeredTriangles& topo,
                               const RepairOptions& o) {
  if (topo.adjacent.size() != curves.size())
    throw Error(ErrorKind::Internal, "repair: the layered triangles were built for " +
                                std::to_string(topo.adjacent.size()) + " curves, got " +
                                std::to_string(curves.size()));
  RepairStats stats;
  stats.invalidBefore = countInvalid(curves, topo, o.prism);
  int invalid = stats.invalidBefore;
  if (o.smooth && invalid > 0) {
    const SmoothingStats s = smoothGrowthCurves(curves, topo, o.smoothing, o.prism);
    stats.smoothedCurves = s.smoothedCurves;
    invalid = s.invalidAfter;
  }
  stats.invalidAfterSmoothing = invalid;
  if (o.shrink && invalid > 0) {
    const ShrinkStats s = shrinkGrowthCurves(curves, topo, o.shrinking, o.prism);
    stats.shrunkCurves = s.shrunkCurves;
    stats.gradedCurves = s.gradedCurves;
    invalid = s.invalidAfter;
  }
  stats.invalidAfterShrinking = invalid;
  if (o.prune && invalid > 0) {
    const PruneStats s = pruneGrowthCurves(curves, topo, o.pruning, o.prism);
    stats.prunedCurves = s.prunedCurves;
    stats.removedLayers = s.removedLayers;
    invalid = s.invalidAfter;
  }
  stats.remainingInvalid = invalid;
  for (const GrowthCurve& c : curves)
    if (c.layerCount() == 0) ++stats.zeroLayerCurves;
  return stats;
}

}  // namespace galm::layers
