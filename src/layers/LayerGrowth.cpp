#include "layers/LayerGrowth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <string>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Parallel.h"
#include "common/Predicates.h"
#include "layers/LayerCells.h"
#include "layers/LayerBuild.h"
#include "layers/LayerCollisionRepair.h"

namespace galm::layers {

namespace {

using mesh::Entity;
using mesh::Topo;

std::string pointText(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

// The model face uses that get layers: decided once per use at its face's centroid (a use
// bounding no region cannot grow layers anywhere).
std::set<FaceUse> layeredUsesOf(const model::Model& model, const LayerSpecSource& specs) {
  std::set<FaceUse> uses;
  if (!specs) return uses;
  for (int f = 0; f < model.count(2); ++f) {
    const Vec3 c = model.centroid(EntityId{2, f});
    for (int side : {-1, +1}) {
      FaceUse use{f, side};
      if (model.regionOf(use) && specs(use, c)) uses.insert(use);
    }
  }
  return uses;
}

}  // namespace

LayerSpecSource layerSpecsOf(const attrib::AttributeSet& attributes) {
  return [&attributes](FaceUse use, const Vec3& p) -> std::optional<attrib::LayerStack> {
    const attrib::UseLayers* layers = attributes.layersOf(use);
    if (!layers) return std::nullopt;
    return attributes.stackAt(*layers, p);
  };
}

bool anyLayeredUse(const model::Model& model, const LayerSpecSource& specs) {
  return !layeredUsesOf(model, specs).empty();
}

namespace {

// The layer stack of a face-use subset at its vertex: the spec of its use with the fewest
// layers (the others transition down to it, 7.8). Throws if a layered use has none there.
attrib::LayerStack subsetStack(const mesh::Mesh& m, const FaceUseSubset& subset,
                               const LayerSpecSource& specs, const Vec3& x) {
  std::optional<attrib::LayerStack> stack;
  for (MeshFaceUse u : subset.uses) {
    const FaceUse mu = modelUseOf(m, u);
    std::optional<attrib::LayerStack> s;
    try {
      s = specs(mu, x);
    } catch (const Error& e) {  // a formula that is not valid here (an input error of the laws)
      if (e.kind() != ErrorKind::Input) throw;
      throwMeshing("layers: model face " + std::to_string(mu.face) + ": " + e.what() + " at " +
                   pointText(x));
    }
    if (!s || s->count < 1)
      throwMeshing("layers: model face " + std::to_string(mu.face) +
                   " has layers but none are given at " + pointText(x));
    if (!stack || s->count < stack->count) stack = std::move(s);
  }
  return *stack;
}

// True if a model face use without layers bounds `region` at vertex v: the layers must end
// there (Fig. 7.15).
bool touchesUnlayered(const mesh::Mesh& m, const model::Model& model, Entity v, int region,
                      const std::set<FaceUse>& layered) {
  for (Entity t : m.computeAdjacent(v, 2)) {
    const EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    for (int side : {-1, +1}) {
      const FaceUse use{on.tag, side};
      const auto r = model.regionOf(use);
      if (r && *r == region && !layered.count(use)) return true;
    }
  }
  return false;
}

// Fig. 7.15: curves at distance d (along the curve triangles' edges) from a curve that was
// given no layers keep only the layers whose tops lie below slope * d. Returns the number
// of curves that lost layers; `limit` gets each curve's bound (+infinity if unbounded).
int endLayers(std::vector<GrowthCurve>& curves, const LayeredTriangles& topo,
              const std::vector<char>& source, double slope, std::vector<double>& limit) {
  std::vector<double> dist(curves.size(), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (size_t c = 0; c < curves.size(); ++c)
    if (source[c]) dist[c] = 0, queue.push({0.0, int(c)});
  while (!queue.empty()) {
    const auto [d, c] = queue.top();
    queue.pop();
    if (d > dist[c]) continue;
    for (int j : topo.adjacent[c]) {
      const double nd = d + (curves[j].nodes.front() - curves[c].nodes.front()).norm();
      if (nd < dist[j]) dist[j] = nd, queue.push({nd, j});
    }
  }
  int ended = 0;
  limit.assign(curves.size(), INFINITY);
  for (size_t c = 0; c < curves.size(); ++c) {
    GrowthCurve& curve = curves[c];
    if (std::isfinite(dist[c])) limit[c] = slope * dist[c];
    if (!std::isfinite(dist[c]) || curve.layerCount() == 0) continue;
    const double bound = slope * dist[c];
    int keep = 0;
    while (keep < curve.layerCount() &&
           (curve.nodes[size_t(keep) + 1] - curve.nodes.front()).norm() <= bound * (1 + 1e-9))
      ++keep;
    if (keep < curve.layerCount()) {
      truncateGrowthCurve(curve, keep);
      ++ended;
    }
  }
  return ended;
}

std::string cellText(const std::vector<GrowthCurve>& curves, const CurveTriangle& t, int l,
                     const PrismCheck& check) {
  const bool inverted = std::find(check.positive.begin(), check.positive.end(), false) !=
                        check.positive.end();
  char detail[128];
  std::snprintf(detail, sizeof detail, "%s (largest dihedral %.1f deg)",
                inverted ? "an inverted tet" : "a flat tet", check.maxDihedralDeg);
  return "layer " + std::to_string(l) + " of a " +
         (t.kind == ConstructKind::Prism ? "prism" : "blend") + " on model face " +
         std::to_string(t.face) + " near " + pointText(curves[t.curves[0]].nodes.front()) +
         " has " + detail;
}

// Phase 1 of the layer stage, step by step in the order of the thesis: growth curves and
// their directions (4.2, 5.4-5.6), the coincident curves of 5.6 (g), proximity, the
// columns and blends (7.9), convergence and the ending of layers at faces without layers
// (Fig. 7.15), validity and collision repair (ch. 6, 8.3), and the checks that peel curves
// or faces and run phase 1 again (7.6's fallback). Nothing is added to the mesh until
// every check has passed; then phase 2 (LayerBuild.h) builds the entities. Members are
// named as the steps use them.
class LayerGrower {
 public:
  LayerGrower(mesh::Mesh& mesh, const model::Model& model, const LayerSpecSource& specs,
              const LayerOptions& options, const std::set<FaceUse>& layered);
  // Runs phase 1 until it passes, then phase 2.
  LayerResult run();

 private:
  void startAttempt();
  void makeGrowthCurves();
  void shareCurvesAcrossInterfaces();
  void endInterferingCurves();
  void makeColumns();
  void makeBlends();
  LayeredTriangles limitAndEndLayers();
  void repairCurves(const LayeredTriangles& topo);
  void projectBoundaryCurves();
  bool peelInvalidCells();
  bool planRetriangulation();

  mesh::Mesh& m;
  const model::Model& model;
  const LayerSpecSource& specs;
  const LayerOptions& options;
  const std::set<FaceUse>& layered;
  // Face-use subsets per vertex (5.4-5.5), grouped by vertex (the list is by vertex index).
  std::vector<FaceUseSubset> subsets;
  std::map<int, std::vector<const FaceUseSubset*>> subsetsOfVertex;

  // What earlier attempts peeled (kept from attempt to attempt): faces whose
  // retriangulation (7.6) was refused or whose cells stayed invalid, with why; and
  // boundary curves, as (base vertex, region), under a layer cell that stays invalid. Only
  // when peeling curves is not enough is the whole face peeled.
  std::set<int> peeled;
  std::vector<std::pair<int, std::string>> peeledFaces;
  std::set<std::pair<int, int>> peeledCurves;

  // The attempt under way.
  LayerResult result;
  std::vector<CurveTriangle> triangles;
  std::vector<UseColumn> columns;
  RetriangulationPlans plans;
  std::vector<Vec3> direction;                 // unit growth direction per curve
  std::vector<std::vector<Vec3>> seenFrom;     // face-use normals each curve must see
  std::vector<char> endedHere;                 // curves given no layers (Fig. 7.15)
  std::vector<int> curveRegion;                // model region each curve grows into
  std::vector<std::vector<int>> junctionFaces; // faces without layers each curve borders
  // (vertex, mesh face use) -> curve: by use (curveSlot), the curve at each of its
  // triangle's vertices in their order, -1 for none. An array, not a map: it has three
  // entries per wall triangle, and a map of them took a tenth of the layer stage.
  std::vector<std::array<int, 3>> curveAt;
  static size_t curveSlot(MeshFaceUse u) { return 2 * size_t(u.face.index) + (u.side > 0 ? 1 : 0); }
  // The corner of triangle t at vertex index vi (0, 1 or 2), or -1.
  int cornerOf(int vi, Entity t) const {
    const auto vs = m.vertices(t);
    for (int k = 0; k < 3; ++k)
      if (vs[k].index == vi) return k;
    return -1;
  }
  // The curve of use u at vertex index vi, or -1.
  int curveOf(int vi, MeshFaceUse u) const {
    const size_t slot = curveSlot(u);
    const int k = cornerOf(vi, u.face);
    return slot < curveAt.size() && k >= 0 ? curveAt[slot][size_t(k)] : -1;
  }
};

LayerGrower::LayerGrower(mesh::Mesh& mesh, const model::Model& model, const LayerSpecSource& specs,
                         const LayerOptions& options, const std::set<FaceUse>& layered)
    : m(mesh), model(model), specs(specs), options(options), layered(layered) {
  const UsablePredicate usable = [&layered](FaceUse u) { return layered.count(u) > 0; };
  subsets = growthCurveSubsetsOfMesh(m, model, usable, options.subsets);
  for (const FaceUseSubset& s : subsets) subsetsOfVertex[s.vertex.index].push_back(&s);
}

LayerResult LayerGrower::run() {
  for (;;) {
    startAttempt();
    makeGrowthCurves();
    shareCurvesAcrossInterfaces();
    endInterferingCurves();
    // Proximity: no stack takes more of the gap to the opposite wall than the rule allows.
    result.counts.thinnedCurves = limitByProximity(m, result.curves, direction, options.proximity);
    makeColumns();
    makeBlends();
    const LayeredTriangles topo = limitAndEndLayers();
    repairCurves(topo);
    projectBoundaryCurves();
    if (peelInvalidCells()) continue;
    result.counts.growthCurves = int(result.curves.size());
    if (!planRetriangulation()) break;
  }
  result.peeledFaces = peeledFaces;
  buildLayerMesh(m, model, triangles, columns, plans, result);
  return std::move(result);
}

void LayerGrower::startAttempt() {
  result = LayerResult{};
  result.layeredUses.assign(layered.begin(), layered.end());
  triangles.clear();
  columns.clear();
  direction.clear();
  seenFrom.clear();
  endedHere.clear();
  curveRegion.clear();
  junctionFaces.clear();
  curveAt.clear();
}

// One growth curve per face-use subset, in the direction of 4.2; at a face without layers
// a boundary growth curve on it where 5.6's checks accept one, else a curve without layers.
void LayerGrower::makeGrowthCurves() {
  std::vector<GrowthCurve>& curves = result.curves;
  // Each subset's curve from the subset alone, in parallel: its growth direction (4.2), its
  // region, its layer stack and, beside a face without layers, its boundary-curve choice
  // (5.6). Then the curves are taken in the order of the subsets, by vertex. An error (a
  // stack the laws cannot give at a vertex) is kept with its subset and thrown in that
  // order, so that the same input reports the same vertex whatever the thread count.
  struct SubsetCurve {
    int vertex = -1, indexAtVertex = 0, countAtVertex = 0;
    std::vector<Vec3> normals;
    Vec3 direction = Vec3::Zero();
    int region = -1;
    attrib::LayerStack stack;
    bool ended = false;
    int junction = -1, junctionFace = -1;
    std::vector<int> junctionFaces;
    std::optional<GrowthCurve> curve;
    std::exception_ptr error;
  };
  std::vector<SubsetCurve> made;
  std::vector<const FaceUseSubset*> ordered;
  for (const auto& [vi, list] : subsetsOfVertex)
    for (size_t j = 0; j < list.size(); ++j) {
      ordered.push_back(list[j]);
      SubsetCurve& k = made.emplace_back();
      k.vertex = vi;
      k.indexAtVertex = int(j);
      k.countAtVertex = int(list.size());
    }
  parallelFor(ordered.size(), 256, [&](size_t i) {
    SubsetCurve& out = made[i];
    try {
      const FaceUseSubset& subset = *ordered[i];
      const Entity v{Topo::Vertex, out.vertex};
      const Vec3& x = m.point(v);
      for (MeshFaceUse u : subset.uses) out.normals.push_back(normalOf(m, u));
      const GrowthDirection dir = growthDirection(out.normals, options.direction);
      out.region = *model.regionOf(modelUseOf(m, subset.uses.front()));
      for (MeshFaceUse u : subset.uses)
        GALM_CHECK(*model.regionOf(modelUseOf(m, u)) == out.region, "a face-use subset spans two regions");
      out.stack = subsetStack(m, subset, specs, x);
      Vec3 d = dir.direction;
      if (!(d.norm() > 0)) d = out.normals.front();
      // No direction every face use sees (a needle-like corner): no layers here, the
      // neighbours transition down to it. A face without layers next to it: a boundary
      // growth curve on that face (5.6), or, where the checks reject it, the same.
      out.ended = !dir.visible;
      EntityId nodesOn{};  // a boundary curve's model edge or face
      if (touchesUnlayered(m, model, v, out.region, layered)) {
        JunctionChoice choice = chooseBoundaryCurve(m, model, subset, out.region, layered, d, out.stack,
                                                    options.boundaryCurves);
        out.junctionFaces = choice.faces;
        for (int f : choice.faces)
          if (choice.check == JunctionCheck::Accepted && peeled.count(f))
            choice.check = JunctionCheck::Retriangulation;
        if ((choice.check == JunctionCheck::Accepted || choice.check == JunctionCheck::WideAngle) &&
            peeledCurves.count({out.vertex, out.region}))
          choice.check = JunctionCheck::Retriangulation;
        out.junction = int(choice.check);
        out.junctionFace = choice.face;
        if (choice.check == JunctionCheck::Accepted && dir.visible) {
          d = choice.direction;
          nodesOn = choice.edge >= 0 ? EntityId{1, choice.edge} : EntityId{2, choice.face};
        } else if (choice.check != JunctionCheck::WideAngle) {
          out.ended = true;  // (a WideAngle curve is the interior one, d as it is)
        }
      }
      out.curve = makeInteriorGrowthCurve(v, x, m.classification(v), out.indexAtVertex, d,
                                          out.ended ? attrib::LayerStack{} : out.stack, EntityId{3, out.region});
      if (nodesOn.valid())
        for (size_t k = 1; k < out.curve->classification.size(); ++k) out.curve->classification[k] = nodesOn;
      out.direction = d.normalized();
    } catch (...) {
      out.error = std::current_exception();
    }
  });
  curveAt.assign(2 * size_t(m.capacity(Topo::Triangle)), {-1, -1, -1});
  for (size_t i = 0; i < made.size(); ++i) {
    SubsetCurve& k = made[i];
    if (k.error) std::rethrow_exception(k.error);
    const int c = int(curves.size());
    curves.push_back(std::move(*k.curve));
    if (k.junction >= 0) ++result.counts.junctionCurves[size_t(k.junction)];
    result.requested.push_back(k.stack);
    curveRegion.push_back(k.region);
    result.junction.push_back(k.junction);
    result.junctionFace.push_back(k.junctionFace);
    junctionFaces.push_back(std::move(k.junctionFaces));
    direction.push_back(k.direction);
    seenFrom.push_back(std::move(k.normals));
    endedHere.push_back(k.ended ? 1 : 0);
    result.curvesAtBase.push_back(k.countAtVertex);
    result.isBlendCurve.push_back(0);
    for (MeshFaceUse u : ordered[i]->uses) {
      const int corner = cornerOf(k.vertex, u.face);
      GALM_CHECK(corner >= 0, "a face-use subset has a use whose triangle is not at its vertex");
      curveAt[curveSlot(u)][size_t(corner)] = c;
    }
  }
}

void LayerGrower::shareCurvesAcrossInterfaces() {
  std::vector<GrowthCurve>& curves = result.curves;
  // Boundary curves of two regions at one vertex on one face, in one direction: a wall
  // that runs on across an interface face (a body cut by a block interface). They are
  // one curve, shared by the columns of both regions (the coincident curves of 5.6 (g)),
  // so the layers continue through the interface instead of ending at it.
  result.sharedWith.assign(curves.size(), -1);
  {
    // (base, the face or model edge the nodes lie on) -> curves
    std::map<std::pair<int, EntityId>, std::vector<int>> onFaceAt;
    for (size_t c = 0; c < curves.size(); ++c)
      if (curves[c].layerCount() > 0 && curves[c].isBoundary())
        onFaceAt[{curves[c].base.index, curves[c].classification[1]}].push_back(int(c));
    const double cosTwin = std::cos(options.boundaryCurves.sharedCurveDeg * M_PI / 180.0);
    for (const auto& [key, list] : onFaceAt)
      for (size_t i = 0; i < list.size(); ++i) {
        const int a = list[i];
        if (result.sharedWith[size_t(a)] >= 0) continue;
        for (size_t j = i + 1; j < list.size(); ++j) {
          const int b = list[j];
          if (result.sharedWith[size_t(b)] >= 0 || curveRegion[size_t(a)] == curveRegion[size_t(b)] ||
              !(direction[size_t(a)].dot(direction[size_t(b)]) > cosTwin))
            continue;
          for (auto& corners : curveAt)
            for (int& c : corners)
              if (c == b) c = a;
          seenFrom[size_t(a)].insert(seenFrom[size_t(a)].end(), seenFrom[size_t(b)].begin(),
                                     seenFrom[size_t(b)].end());
          truncateGrowthCurve(curves[size_t(b)], 0);
          result.sharedWith[size_t(b)] = a;
        }
      }
  }
}

void LayerGrower::endInterferingCurves() {
  std::vector<GrowthCurve>& curves = result.curves;
  // 5.6 (g) across an interface face: where the layers of two regions meet one interface
  // face at a vertex, their curves there are one shared curve, or neither grows. A
  // curve of one side on the face next to the other side's ended (or differently
  // turned) curve would put the two sides' layer faces over each other on the face;
  // with both ended, the two sides' transition cells make the same faces there.
  {
    std::map<int, std::vector<int>> atBase;  // base vertex -> curves with a junction
    for (size_t c = 0; c < curves.size(); ++c)
      if (result.junction[c] >= 0 && result.sharedWith[c] < 0) atBase[curves[c].base.index].push_back(int(c));
    auto facesOf = [&](int c) {
      return curves[size_t(c)].layerCount() > 0 && curves[size_t(c)].isBoundary()
                 ? facesAround(model, curves[size_t(c)].classification[1])
                 : junctionFaces[size_t(c)];
    };
    auto interfaceOf = [&](int f, int r1, int r2) {
      const auto a = model.regionOf(FaceUse{f, -1}), b = model.regionOf(FaceUse{f, +1});
      return a && b && ((*a == r1 && *b == r2) || (*a == r2 && *b == r1));
    };
    std::vector<int> interfering;
    for (const auto& [base, list] : atBase)
      for (int a : list) {
        if (curves[size_t(a)].layerCount() == 0 || !curves[size_t(a)].isBoundary()) continue;
        const std::vector<int> fa = facesOf(a);
        bool clash = false;
        for (int b : list) {
          if (b == a || curveRegion[size_t(b)] == curveRegion[size_t(a)]) continue;
          for (int f : facesOf(b))
            clash = clash || (std::binary_search(fa.begin(), fa.end(), f) &&
                              interfaceOf(f, curveRegion[size_t(a)], curveRegion[size_t(b)]));
        }
        if (clash) interfering.push_back(a);
      }
    for (int a : interfering) {
      truncateGrowthCurve(curves[size_t(a)], 0);
      endedHere[size_t(a)] = 1;
      for (size_t c = 0; c < curves.size(); ++c)  // it and the curves it stands for
        if ((int(c) == a || result.sharedWith[c] == a) &&
            result.junction[c] == int(JunctionCheck::Accepted)) {
          --result.counts.junctionCurves[size_t(JunctionCheck::Accepted)];
          ++result.counts.junctionCurves[size_t(JunctionCheck::Interference)];
          result.junction[c] = int(JunctionCheck::Interference);
        }
    }
  }
}

void LayerGrower::makeColumns() {
  // Columns: one per layered mesh face use, counter-clockwise seen from the layers.
  for (Entity t : m.entities(2)) {
    const EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    for (int side : {-1, +1}) {
      const MeshFaceUse use{t, side};
      const FaceUse mu = modelUseOf(m, use);
      if (!layered.count(mu)) continue;
      const auto vs = m.vertices(t);
      UseColumn col;
      col.use = use;
      col.vertices = side > 0 ? std::array<Entity, 3>{vs[0], vs[1], vs[2]}
                              : std::array<Entity, 3>{vs[0], vs[2], vs[1]};
      col.region = *model.regionOf(mu);
      col.face = on.tag;
      for (int i = 0; i < 3; ++i) {
        const int c = curveOf(col.vertices[i].index, use);
        GALM_CHECK(c >= 0, "a vertex of a layered triangle has no growth curve");
        col.curves[i] = c;
      }
      columns.push_back(col);
      result.faceUses.push_back(LayeredFaceUse{mu, t, col.curves});
    }
  }
  result.layeredTriangles = int(columns.size());
}

void LayerGrower::makeBlends() {
  std::vector<GrowthCurve>& curves = result.curves;
  // Blends between the columns, with the extra curves of wide blends (7.9, eq. 7.2). An
  // extra curve between two curves on a face lies on that face too (its classification
  // is taken from the curve it is like, and its direction turns in the face's plane).
  const MakeBlendCurve makeBlendCurve = [&](Entity v, const Vec3& d, int like) {
    const int c = int(curves.size());
    GrowthCurve curve = makeInteriorGrowthCurve(v, m.point(v), m.classification(v), -1, d,
                                                curves[like].layers,
                                                EntityId{3, curveRegion[size_t(like)]});
    curve.classification.assign(curve.nodes.size(), curves[like].classification.back());
    curve.classification[0] = m.classification(v);
    curves.push_back(std::move(curve));
    result.requested.push_back(result.requested[like]);
    curveRegion.push_back(curveRegion[size_t(like)]);
    result.sharedWith.push_back(-1);
    result.junction.push_back(-1);
    junctionFaces.emplace_back();
    result.junctionFace.push_back(-1);
    direction.push_back(d);
    seenFrom.push_back({d});
    endedHere.push_back(0);
    result.curvesAtBase.push_back(0);
    result.isBlendCurve.push_back(1);
    return c;
  };
  const BlendResult blends =
      buildBlends(m, columns, curves, direction, makeBlendCurve, options.blends);
  if (!blends.untriangulated.empty())
    throwMeshing("layers: the vertex blend at " + pointText(m.point(blends.untriangulated[0])) +
                 " cannot be closed: its growth curves do not surround a convex cone");
  for (const UseColumn& col : columns)
    triangles.push_back(CurveTriangle{col.curves, ConstructKind::Prism, col.region, col.face});
  triangles.insert(triangles.end(), blends.triangles.begin(), blends.triangles.end());
  result.counts.blendCurves = blends.blendCurves;
  result.counts.edgeBlends = blends.edgeBlends;
  result.counts.vertexBlends = blends.vertexBlends;
  result.counts.blendTriangles = int(blends.triangles.size());
}

// The curve triangles' topology; converging neighbours limited and the layers ended at
// faces without layers (Fig. 7.15).
LayeredTriangles LayerGrower::limitAndEndLayers() {
  std::vector<GrowthCurve>& curves = result.curves;
  std::vector<std::array<int, 3>> triples;
  for (const CurveTriangle& t : triangles) triples.push_back(t.curves);
  LayeredTriangles topo = makeLayeredTriangles(int(curves.size()), triples, seenFrom);
  // Converging neighbours (concave corners, pockets): limited before validity is checked.
  result.counts.convergedCurves =
      limitByConvergence(curves, topo, direction, options.proximity);

  // Layers end at faces without layers where no boundary curve could be grown (Fig.
  // 7.15), then validity (ch. 6).
  result.counts.endedCurves =
      int(std::count(endedHere.begin(), endedHere.end(), 1)) +
      endLayers(curves, topo, endedHere, options.endSlope, result.endingLimit);
  return topo;
}

// Validity (ch. 6: smoothing, shrinking, pruning), then collisions (8.3) and validity in
// turn until neither changes anything.
void LayerGrower::repairCurves(const LayeredTriangles& topo) {
  std::vector<GrowthCurve>& curves = result.curves;
  RepairOptions repair = options.repair;
  repair.prism = options.prisms;
  repair.pruning.maxSlopeDeg = options.pruneSlopeDeg;
  std::vector<char> slopeAllowed(curves.size(), 0);
  for (size_t c = 0; c < curves.size(); ++c)
    slopeAllowed[c] = curves[c].layerCount() > 0 &&
                      curveHeight(curves[c]) >= 0.99 * result.requested[c].total;
  repair.pruning.slopeAllowed = &slopeAllowed;
  double thinnest = INFINITY;
  for (const attrib::LayerStack& s : result.requested)
    if (s.count > 0) thinnest = std::min(thinnest, s.first);
  if (std::isfinite(thinnest))
    repair.shrinking.minLayerThickness =
        std::max(repair.shrinking.minLayerThickness, 1e-3 * thinnest);
  const RepairStats repaired = repairGrowthCurves(curves, topo, repair);
  result.counts.smoothedCurves = repaired.smoothedCurves;
  result.counts.shrunkCurves = repaired.shrunkCurves;
  result.counts.prunedCurves = repaired.prunedCurves;
  // Collisions (8.3) and validity (ch. 6) alternate until neither changes anything:
  // lowering curves can leave cells invalid, and the validity repair (smoothing moves tops
  // sideways) can move tops into other faces.
  constexpr int kMaxPasses = 8;
  for (int pass = 0;; ++pass) {
    const CollisionRepairStats c =
        repairCollisions(m, model, curves, triangles, topo, layered, repair, options.clearance);
    CollisionRepairStats& all = result.collisions;
    if (pass == 0) {
      all.firstPairs = c.firstPairs;
      all.checkedFaces = c.checkedFaces;
      all.flatTops = c.flatTops;
    }
    all.foldedTops += c.foldedTops;
    all.changedCurves += c.changedCurves;
    all.rounds += c.rounds;
    all.recheckedFaces += c.recheckedFaces;
    ++all.passes;
    if (c.changedCurves == 0) break;  // nothing collides
    const RepairStats again = repairGrowthCurves(curves, topo, repair);
    result.counts.smoothedCurves += again.smoothedCurves;
    result.counts.shrunkCurves += again.shrunkCurves;
    result.counts.prunedCurves += again.prunedCurves;
    if (again.invalidBefore == 0) break;  // nothing moved: no collision is new
    if (pass + 1 == kMaxPasses) {
      if (anyCollisions(m, model, curves, triangles, layered, options.clearance))
        throwMeshing("layers: the boundary layers still run into each other after " +
                     std::to_string(kMaxPasses) +
                     " passes of the collision and the validity repair");
      break;
    }
  }
  result.counts.collisionCurves = result.collisions.changedCurves;
}

void LayerGrower::projectBoundaryCurves() {
  std::vector<GrowthCurve>& curves = result.curves;
  // Boundary growth curves were grown straight along the face's tangent plane: their
  // nodes go onto the true face now (closest points; on a plane they are there already).
  for (GrowthCurve& c : curves)
    for (size_t k = 1; k < c.nodes.size(); ++k) {
      const EntityId on = c.classification[k];
      if (on.dim == 2) c.nodes[k] = model.closestPointOnFace(on.tag, c.nodes[k]).point;
      if (on.dim == 1) c.nodes[k] = model.closestPointOnEdge(on.tag, c.nodes[k]).point;
    }
}

// True if cells left invalid peeled curves or faces: phase 1 runs again.
bool LayerGrower::peelInvalidCells() {
  std::vector<GrowthCurve>& curves = result.curves;
  // A cell left invalid on boundary curves peels those curves (7.6's fallback: their
  // layers end there instead, the neighbourhood is rebuilt around interior curves) and
  // phase 1 runs again; a cell still invalid on peeled curves peels their faces; any other
  // is an error.
  std::set<int> invalidOn;
  std::set<std::pair<int, int>> invalidCurves;
  // Every cell checked in parallel (a flag per triangle: all its cells valid), then the
  // invalid ones taken in order.
  std::vector<char> allValid(triangles.size(), 1);
  parallelFor(triangles.size(), 2048, [&](size_t t) {
    for (int l = 0; l < cellCount(curves, triangles[t].curves) && allValid[t]; ++l)
      allValid[t] = checkCell(curves, triangles[t].curves, l, options.prisms).valid ? 1 : 0;
  });
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int l = 0; !allValid[t] && l < cellCount(curves, triangles[t].curves); ++l) {
      const PrismCheck check = checkCell(curves, triangles[t].curves, l, options.prisms);
      if (check.valid) continue;
      std::set<int> faces;
      std::set<std::pair<int, int>> onCurves;  // its boundary curves not yet peeled
      for (int c : triangles[t].curves) {
        // An interior curve kept at a wide junction (WideAngle) peels like a boundary one.
        const bool wide = result.junction[size_t(c)] == int(JunctionCheck::WideAngle);
        if ((curves[size_t(c)].isBoundary() || wide) && curves[size_t(c)].layerCount() > 0) {
          if (!wide)
            for (int f : facesAround(model, curves[size_t(c)].classification[1]))
              if (!layered.count(FaceUse{f, +1}) || !layered.count(FaceUse{f, -1})) faces.insert(f);
          const std::pair<int, int> key{curves[size_t(c)].base.index, curveRegion[size_t(c)]};
          if (!peeledCurves.count(key)) onCurves.insert(key);
        }
      }
      if (!onCurves.empty()) {
        invalidCurves.insert(onCurves.begin(), onCurves.end());
        continue;
      }
      bool peelable = false;
      for (int f : faces) peelable = peelable || !peeled.count(f);
      if (!peelable)
        throwMeshing("layers: " + cellText(curves, triangles[t], l, check) +
                     " after the repair (smoothing, shrinking, pruning)");
      invalidOn.insert(faces.begin(), faces.end());
    }
  if (!invalidCurves.empty() || !invalidOn.empty()) {
    peeledCurves.insert(invalidCurves.begin(), invalidCurves.end());
    for (int f : invalidOn)
      if (peeled.insert(f).second)
        peeledFaces.emplace_back(f, "a layer cell running onto it stays invalid after the repair");
    return true;
  }
  return false;
}

// True if a face's retriangulation was refused: it is peeled and phase 1 runs again.
bool LayerGrower::planRetriangulation() {
  std::vector<GrowthCurve>& curves = result.curves;
  // Model face retriangulation (7.6): planned now, carried out with the tets below.
  plans = planFaceRetriangulation(m, model, curves, findFootprint(m, model, curves, triangles),
                                  options.retriangulation);
  if (plans.refused.empty()) return false;
  for (const auto& [face, why] : plans.refused) {
    peeled.insert(face);
    peeledFaces.emplace_back(face, why);
  }
  return true;
}

}  // namespace

LayerResult growLayers(mesh::Mesh& m, const model::Model& model, const LayerSpecSource& specs,
                       const LayerOptions& options) {
  const std::set<FaceUse> layered = layeredUsesOf(model, specs);
  if (layered.empty()) {
    LayerResult none;
    return none;
  }
  return LayerGrower(m, model, specs, options, layered).run();
}


}  // namespace galm::layers
