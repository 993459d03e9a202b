#include "layers/LayerCells.h"

#include <algorithm>

#include "common/Predicates.h"
#include "mesh/Quality.h"

namespace galm::layers {

namespace {

int clampedLevel(const GrowthCurve& c, int level) {
  return std::clamp(level, 0, c.layerCount());
}

}  // namespace

NodeKey nodeKeyOf(const std::vector<GrowthCurve>& curves, int c, int level) {
  const int k = clampedLevel(curves[c], level);
  if (k == 0) return NodeKey{-1, curves[c].base.index};
  return NodeKey{c, k};
}

const Vec3& nodePointOf(const std::vector<GrowthCurve>& curves, int c, int level) {
  return curves[c].nodes[size_t(clampedLevel(curves[c], level))];
}

int cellCount(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t) {
  return std::max({curves[t[0]].layerCount(), curves[t[1]].layerCount(),
                   curves[t[2]].layerCount()});
}

namespace {

// A cell's tets as corners of its six nodes (bottom 0 1 2, top 3 4 5): what cellTets and
// cellTetKeys both give, without the heap.
struct CellSplit {
  std::array<NodeKey, 6> keys;              // the nodes' identities
  std::array<const Vec3*, 6> points;        // and points
  std::array<std::array<int, 4>, 8> tets;   // each tet's corners, count of them used
  int count = 0;
};

CellSplit splitCell(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t, int layer) {
  CellSplit split;
  std::array<NodeKey, 6>& keys = split.keys;
  std::array<const Vec3*, 6>& points = split.points;
  // The order of the vertex-ID rule: base vertices by index, then curve nodes by their base
  // vertex, curve and level. Keeping the curves of one vertex together (a blend's fan among
  // them, whose curves are made after every other) puts a blend cell's lone curve before or
  // after both curves of the fan; between them it would set the quads' diagonals crosswise,
  // and that split leaves a sliver (176 degrees at the first fan step of a wing's tip) where
  // the other two are fine.
  std::array<std::array<int, 4>, 6> order;
  for (int i = 0; i < 6; ++i) {
    const int level = layer + i / 3;
    keys[i] = nodeKeyOf(curves, t[i % 3], level);
    points[i] = &nodePointOf(curves, t[i % 3], level);
    order[i] = keys[i].curve < 0 ? std::array<int, 4>{0, keys[i].level, 0, 0}
                                 : std::array<int, 4>{1, curves[t[i % 3]].base.index, keys[i].curve, keys[i].level};
  }
  // The cell's faces, oriented outwards (bottom 0 1 2 is counter-clockwise seen from the
  // top): bottom, top, and the side over each base edge.
  static constexpr int kFaces[5][4] = {
      {0, 2, 1, -1}, {3, 4, 5, -1}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  // Fixed-size buffers, no heap: this runs for every cell of every validity check.
  std::array<std::array<int, 3>, 8> boundary;  // triangles, local corner indices
  int boundaryCount = 0;
  for (const auto& face : kFaces) {
    // Drop corners that coincide with the previous one (collapsed edges).
    std::array<int, 4> poly;
    int n = 0;
    for (int v : face) {
      if (v < 0) break;
      if (n > 0 && keys[poly[n - 1]] == keys[v]) continue;
      poly[n++] = v;
    }
    while (n > 1 && keys[poly[0]] == keys[poly[n - 1]]) --n;
    if (n == 3) {
      boundary[boundaryCount++] = {poly[0], poly[1], poly[2]};
    } else if (n == 4) {
      // The diagonal from the smallest node (7.3): decided by the quad alone, so the
      // neighbouring cell splits it the same way.
      int k = 0;
      for (int i = 1; i < 4; ++i)
        if (order[poly[i]] < order[poly[k]]) k = i;
      boundary[boundaryCount++] = {poly[k], poly[(k + 1) % 4], poly[(k + 2) % 4]};
      boundary[boundaryCount++] = {poly[k], poly[(k + 2) % 4], poly[(k + 3) % 4]};
    }
  }
  // Two copies of one triangle with opposite orientations are a fold of the collapsed
  // cell (the coincident faces of Fig. 7.13c(ii)): they bound nothing.
  auto same = [&](const std::array<int, 3>& a, const std::array<int, 3>& b) {
    std::array<NodeKey, 3> x{keys[a[0]], keys[a[1]], keys[a[2]]};
    std::array<NodeKey, 3> y{keys[b[0]], keys[b[1]], keys[b[2]]};
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    return x == y;
  };
  std::array<char, 8> folded{};
  for (int i = 0; i < boundaryCount; ++i)
    for (int j = i + 1; j < boundaryCount; ++j)
      if (!folded[i] && !folded[j] && same(boundary[i], boundary[j])) folded[i] = folded[j] = 1;
  // Cone from the smallest node: the tets (v*, f) over the boundary triangles f without it.
  // For a whole prism this is the three-tet split of 7.7 (Fig. 7.8); collapsed cells give
  // the transition and blend tets.
  int star = 0;
  for (int i = 1; i < 6; ++i)
    if (order[i] < order[star]) star = i;
  for (int i = 0; i < boundaryCount; ++i) {
    if (folded[i]) continue;
    const auto& f = boundary[i];
    if (keys[f[0]] == keys[star] || keys[f[1]] == keys[star] || keys[f[2]] == keys[star])
      continue;
    split.tets[size_t(split.count++)] = {star, f[0], f[1], f[2]};
  }
  return split;
}

}  // namespace

std::vector<CellTet> cellTets(const std::vector<GrowthCurve>& curves,
                              const std::array<int, 3>& t, int layer) {
  const CellSplit split = splitCell(curves, t, layer);
  std::vector<CellTet> out(size_t(split.count));
  for (int i = 0; i < split.count; ++i)
    for (int v = 0; v < 4; ++v) {
      out[size_t(i)].keys[size_t(v)] = split.keys[size_t(split.tets[size_t(i)][size_t(v)])];
      out[size_t(i)].points[size_t(v)] = *split.points[size_t(split.tets[size_t(i)][size_t(v)])];
    }
  return out;
}

CellTetKeys cellTetKeys(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t, int layer) {
  const CellSplit split = splitCell(curves, t, layer);
  CellTetKeys out;
  out.count = split.count;
  for (int i = 0; i < split.count; ++i)
    for (int v = 0; v < 4; ++v)
      out.tets[size_t(i)][size_t(v)] = split.keys[size_t(split.tets[size_t(i)][size_t(v)])];
  return out;
}


bool isFullPrism(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t,
                 int layer) {
  for (int c : t)
    if (curves[c].layerCount() <= layer) return false;
  return curves[t[0]].base != curves[t[1]].base && curves[t[1]].base != curves[t[2]].base &&
         curves[t[0]].base != curves[t[2]].base;
}

PrismCheck checkCell(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t,
                     int layer, const PrismCheckOptions& options) {
  PrismCheck check;
  check.positive = {true, true, true};
  const std::vector<CellTet> tets = cellTets(curves, t, layer);
  bool allPositive = true;
  for (size_t i = 0; i < tets.size(); ++i) {
    const auto& p = tets[i].points;
    check.positive[i] = orient3d(p[0], p[1], p[2], p[3]) > 0;
    allPositive = allPositive && check.positive[i];
    check.maxDihedralPerTet[i] = mesh::tetMaxDihedralAngle(p[0], p[1], p[2], p[3]);
    if (check.worstTet < 0 || check.maxDihedralPerTet[i] > check.maxDihedralDeg) {
      check.maxDihedralDeg = check.maxDihedralPerTet[i];
      check.worstTet = int(i);
    }
  }
  check.valid = allPositive && check.maxDihedralDeg < options.maxDihedralDeg;
  return check;
}

ColumnTop columnTop(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& t) {
  ColumnTop top;
  for (int i = 0; i < 3; ++i) top.keys[i] = nodeKeyOf(curves, t[i], curves[t[i]].layerCount());
  top.degenerate = top.keys[0] == top.keys[1] || top.keys[1] == top.keys[2] ||
                   top.keys[0] == top.keys[2];
  return top;
}

}  // namespace galm::layers
