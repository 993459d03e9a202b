#include "layers/LayerReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "common/Check.h"
#include "common/Error.h"

namespace galm::layers {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ValueRange rangeOf(std::vector<double> v) {
  if (v.empty()) return {kNaN, kNaN, kNaN};
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {v.front(), median, v.back()};
}

MeanRange meanRangeOf(const std::vector<double>& v) {
  if (v.empty()) return {kNaN, kNaN, kNaN};
  double sum = 0;
  for (double x : v) sum += x;
  return {*std::min_element(v.begin(), v.end()), sum / double(v.size()),
          *std::max_element(v.begin(), v.end())};
}

double triangleArea(const mesh::Mesh& m, mesh::Entity t) {
  const mesh::EntityList v = m.vertices(t);
  const Vec3 a = m.point(v[0]), b = m.point(v[1]), c = m.point(v[2]);
  return 0.5 * (b - a).cross(c - a).norm();
}

// The first-height test of one curve: it has layers and |t_0 - t_0 requested| <= tol t_0
// requested. A curve without layers has no first layer, so it fails (pruned or ended
// curves are exactly what the share is meant to reveal).
bool firstWithin(const LayerResult& r, int c, double tolerance) {
  const GrowthCurve& curve = r.curves[c];
  if (curve.layerCount() < 1) return false;
  const double want = r.requested[c].first;
  const double got = (curve.nodes[1] - curve.nodes[0]).norm();
  return want > 0 && std::abs(got - want) <= tolerance * want;
}

// The total curve c should have: requested, or where the layers end at a face without
// layers (Fig. 7.15), the height of the requested layers whose tops lie under the
// ending's bound (the ending keeps whole layers).
double targetTotal(const LayerResult& r, int c) {
  const attrib::LayerStack& want = r.requested[c];
  if (c >= int(r.endingLimit.size()) || !(r.endingLimit[c] < want.total)) return want.total;
  const double bound = r.endingLimit[c];
  double kept = 0;
  for (double h : want.heights())
    if (h <= bound * (1 + 1e-9)) kept = h;
  return kept;
}

double achievedTotal(const LayerResult& r, int c) {
  const GrowthCurve& curve = r.curves[c];
  return curve.layerCount() > 0 ? (curve.nodes.back() - curve.nodes.front()).norm() : 0.0;
}

// Thinned: under 99% of its target (a target of zero, the edge where layers end, is met).
bool isThinned(const LayerResult& r, int c) {
  const double target = targetTotal(r, c);
  return target > 0 && achievedTotal(r, c) < 0.99 * target;
}

bool isBlend(const LayerResult& r, int c) {
  return c < int(r.isBlendCurve.size()) && r.isBlendCurve[c];
}

// Distinct base vertices of `curves` (non-blend) and whether each meets the tolerance.
void countWallNodes(const LayerResult& r, const std::set<int>& curves, double tolerance,
                    int& nodes, int& within, std::vector<double>* curvesPerVertex) {
  std::map<int32_t, std::pair<bool, int>> ok;  // base index -> (all within, curvesAtBase)
  for (int c : curves) {
    auto [it, fresh] = ok.try_emplace(r.curves[c].base.index, true, 0);
    it->second.first = it->second.first && firstWithin(r, c, tolerance);
    if (c < int(r.curvesAtBase.size()))
      it->second.second = std::max(it->second.second, r.curvesAtBase[c]);
  }
  nodes = int(ok.size());
  within = 0;
  for (const auto& [v, s] : ok) {
    within += s.first;
    if (curvesPerVertex) curvesPerVertex->push_back(double(s.second));
  }
}

// JSON has no infinity or NaN: write null rather than a silent garbage value.
nlohmann::ordered_json number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::ordered_json toObject(const ValueRange& v) {
  return {{"min", number(v.min)}, {"median", number(v.median)}, {"max", number(v.max)}};
}

nlohmann::ordered_json toObject(const MeanRange& v) {
  return {{"min", number(v.min)}, {"mean", number(v.mean)}, {"max", number(v.max)}};
}

nlohmann::ordered_json toObject(const LayerReport& r) {
  nlohmann::ordered_json j;
  j["status"] = "grown";
  j["tolerance"] = r.tolerance;
  nlohmann::ordered_json faces = nlohmann::ordered_json::array();
  for (const FaceLayerReport& f : r.faces) {
    nlohmann::ordered_json o;
    o["face"] = f.use.face;
    o["side"] = f.use.side;
    o["name"] = f.name;
    o["triangles"] = f.triangles;
    o["curves"] = f.curves;
    o["area"] = number(f.area);
    o["requested"] = {{"first", number(f.requestedFirst)},
                      {"total", number(f.requestedTotal)},
                      {"count", number(f.requestedCount)}};
    o["achieved"] = {{"first", toObject(f.first)},
                     {"total", toObject(f.total)},
                     {"count", toObject(f.count)}};
    o["coverage"] = number(f.coverage);
    o["thinnedShare"] = number(f.thinnedShare);
    o["curvesPerVertex"] = toObject(f.curvesPerVertex);
    o["wallNodes"] = f.wallNodes;
    o["wallNodesWithinTolerance"] = f.wallNodesWithinTolerance;
    o["firstHeightShare"] = number(f.firstHeightShare);
    faces.push_back(std::move(o));
  }
  j["faces"] = std::move(faces);
  const LayerCounts& c = r.counts;
  j["totals"] = {{"layeredTriangles", r.layeredTriangles},
                 {"prisms", r.prisms},
                 {"layerTets", r.layerTets},
                 {"area", number(r.area)},
                 {"coverage", number(r.coverage)},
                 {"thinnedShare", number(r.thinnedShare)},
                 {"wallNodes", r.wallNodes},
                 {"wallNodesWithinTolerance", r.wallNodesWithinTolerance},
                 {"firstHeightShare", number(r.firstHeightShare)},
                 {"growthCurves", c.growthCurves},
                 {"blendCurves", c.blendCurves},
                 {"edgeBlends", c.edgeBlends},
                 {"vertexBlends", c.vertexBlends},
                 {"blendTriangles", c.blendTriangles},
                 {"transitionCells", c.transitionCells},
                 {"transitionsTypeI", c.transitionsTypeI},
                 {"transitionsTypeII", c.transitionsTypeII},
                 {"smoothedCurves", c.smoothedCurves},
                 {"shrunkCurves", c.shrunkCurves},
                 {"prunedCurves", c.prunedCurves},
                 {"endedCurves", c.endedCurves},
                 {"collisionCurves", c.collisionCurves},
                 {"thinnedCurves", c.thinnedCurves},
                 {"convergedCurves", c.convergedCurves}};
  nlohmann::ordered_json junctions = nlohmann::ordered_json::array();
  for (const JunctionReport& row : r.junctions) {
    nlohmann::ordered_json checks = nlohmann::ordered_json::object();
    for (int i = 0; i < kJunctionChecks; ++i)
      if (row.byCheck[size_t(i)]) checks[nameOf(JunctionCheck(i))] = row.byCheck[size_t(i)];
    junctions.push_back({{"edge", row.edge},
                         {"face", row.face},
                         {"curves", row.curves},
                         {"boundaryCurves", row.byCheck[size_t(JunctionCheck::Accepted)]},
                         {"peeledCurves", row.byCheck[size_t(JunctionCheck::Retriangulation)]},
                         {"byCheck", checks},
                         {"wallNodes", row.wallNodes},
                         {"wallNodesWithinTolerance", row.wallNodesWithinTolerance}});
  }
  j["junctions"] = std::move(junctions);
  nlohmann::ordered_json peeled = nlohmann::ordered_json::array();
  for (const auto& [face, why] : r.peeledFaces) peeled.push_back({{"face", face}, {"reason", why}});
  j["peeledFaces"] = std::move(peeled);
  j["fillRefinement"] = {{"wallVertices", r.fillRefinedVertices},
                         {"smallestSize", number(r.fillRefinedSize)}};
  j["retriangulatedFaces"] = c.retriangulatedFaces;
  j["footprintTriangles"] = c.footprintTriangles;
  const CollisionRepairStats& k = r.collisions;
  j["collisions"] = {{"checkedFaces", k.checkedFaces},
                     {"firstPairs", k.firstPairs},
                     {"flatTops", k.flatTops},
                     {"foldedTops", k.foldedTops},
                     {"rounds", k.rounds},
                     {"passes", k.passes},
                     {"recheckedFaces", k.recheckedFaces},
                     {"changedCurves", k.changedCurves}};
  nlohmann::ordered_json worst = nlohmann::ordered_json::array();
  for (const ThinnedPlace& p : r.worst)
    worst.push_back({{"point", {p.point.x(), p.point.y(), p.point.z()}},
                     {"face", p.use.face},
                     {"side", p.use.side},
                     {"targetTotal", number(p.targetTotal)},
                     {"total", number(p.total)},
                     {"requestedCount", p.requestedCount},
                     {"count", p.count}});
  j["worst"] = std::move(worst);
  return j;
}

std::string fmt(double x) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

std::string percent(double x) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * x);
  return buf;
}

std::string slashed(double a, double b, double c) { return fmt(a) + "/" + fmt(b) + "/" + fmt(c); }

}  // namespace

LayerReport makeLayerReport(const LayerResult& r, const mesh::Mesh& m, const model::Model& model,
                            double tolerance) {
  GALM_CHECK(r.requested.size() == r.curves.size(),
             "layer report: one requested stack per growth curve");
  LayerReport out;
  out.tolerance = tolerance;
  out.layeredTriangles = r.layeredTriangles;
  out.prisms = r.prisms;
  out.layerTets = r.layerTets;
  out.counts = r.counts;
  out.collisions = r.collisions;
  out.peeledFaces = r.peeledFaces;
  // Junctions: the curves at the faces without layers, by model edge and face.
  {
    std::map<std::pair<int, int>, JunctionReport> rows;
    std::map<std::pair<int, int>, std::map<int, bool>> nodes;  // base vertex -> all within
    for (size_t c = 0; c < r.curves.size(); ++c) {
      if (c >= r.junction.size() || r.junction[c] < 0) continue;
      const size_t shared = c < r.sharedWith.size() && r.sharedWith[c] >= 0 ? size_t(r.sharedWith[c]) : c;
      const GrowthCurve& curve = r.curves[shared];
      const EntityId on = m.classification(curve.base);
      const std::pair<int, int> key{on.dim == 1 ? on.tag : -1, r.junctionFace[c]};
      JunctionReport& row = rows[key];
      row.edge = key.first, row.face = key.second;
      ++row.curves;
      ++row.byCheck[size_t(r.junction[c])];
      const double want = r.requested[c].first;
      const bool within = want > 0 && curve.layerCount() > 0 &&
                          std::abs((curve.nodes[1] - curve.nodes[0]).norm() - want) <=
                              tolerance * want;
      auto [it, fresh] = nodes[key].emplace(curve.base.index, within);
      if (!fresh) it->second = it->second && within;
    }
    for (auto& [key, row] : rows) {
      row.wallNodes = int(nodes[key].size());
      for (const auto& [v, ok] : nodes[key]) row.wallNodesWithinTolerance += ok ? 1 : 0;
      out.junctions.push_back(row);
    }
  }

  std::map<FaceUse, std::vector<int>> usesOf;  // model face use -> its LayeredFaceUse indices
  for (int i = 0; i < int(r.faceUses.size()); ++i) usesOf[r.faceUses[i].use].push_back(i);

  std::set<int> allCurves;
  std::map<int, FaceUse> useOf;  // a face use each curve serves (the first met)
  double coveredArea = 0, thinnedArea = 0;
  for (const auto& [use, indices] : usesOf) {
    FaceLayerReport f;
    f.use = use;
    f.name = use.face < model.count(2) ? model.name(EntityId{2, use.face}) : std::string();
    if (f.name.empty()) f.name = "face_" + std::to_string(use.face);
    f.triangles = int(indices.size());
    std::set<int> curves;
    double covered = 0, thinned = 0;
    for (int i : indices) {
      const LayeredFaceUse& t = r.faceUses[i];
      const double a = triangleArea(m, t.triangle);
      f.area += a;
      bool full = true, thin = false;
      for (int c : t.curves) {
        GALM_CHECK(c >= 0 && c < int(r.curves.size()), "layer report: curve index out of range");
        full = full && r.curves[c].layerCount() >= r.requested[c].count;
        thin = thin || isThinned(r, c);
        if (!isBlend(r, c)) curves.insert(c);
        useOf.try_emplace(c, use);
      }
      if (full) covered += a;
      if (thin) thinned += a;
    }
    f.coverage = f.area > 0 ? covered / f.area : (covered > 0 ? 1.0 : 0.0);
    f.thinnedShare = f.area > 0 ? thinned / f.area : 0.0;
    coveredArea += covered;
    thinnedArea += thinned;
    out.area += f.area;
    f.curves = int(curves.size());
    std::vector<double> reqFirst, reqTotal, reqCount, first, total, count;
    for (int c : curves) {
      const GrowthCurve& curve = r.curves[c];
      reqFirst.push_back(r.requested[c].first);
      reqTotal.push_back(r.requested[c].total);
      reqCount.push_back(double(r.requested[c].count));
      count.push_back(double(curve.layerCount()));
      if (curve.layerCount() >= 1) {
        first.push_back((curve.nodes[1] - curve.nodes[0]).norm());
        total.push_back((curve.nodes.back() - curve.nodes[0]).norm());
      }
    }
    f.requestedFirst = rangeOf(reqFirst).median;
    f.requestedTotal = rangeOf(reqTotal).median;
    f.requestedCount = rangeOf(reqCount).median;
    f.first = rangeOf(first);
    f.total = rangeOf(total);
    f.count = rangeOf(count);
    std::vector<double> perVertex;
    countWallNodes(r, curves, tolerance, f.wallNodes, f.wallNodesWithinTolerance, &perVertex);
    f.curvesPerVertex = meanRangeOf(perVertex);
    f.firstHeightShare = f.wallNodes ? double(f.wallNodesWithinTolerance) / f.wallNodes : 1.0;
    allCurves.insert(curves.begin(), curves.end());
    out.faces.push_back(std::move(f));
  }
  countWallNodes(r, allCurves, tolerance, out.wallNodes, out.wallNodesWithinTolerance, nullptr);
  out.firstHeightShare = out.wallNodes ? double(out.wallNodesWithinTolerance) / out.wallNodes : 1.0;
  out.coverage = out.area > 0 ? coveredArea / out.area : 0.0;
  out.thinnedShare = out.area > 0 ? thinnedArea / out.area : 0.0;
  // The worst places: thinned wall curves by achieved / target total, lowest first.
  std::vector<std::pair<double, int>> ranked;
  for (int c : allCurves)
    if (isThinned(r, c)) ranked.push_back({achievedTotal(r, c) / targetTotal(r, c), c});
  std::sort(ranked.begin(), ranked.end());
  for (size_t k = 0; k < ranked.size() && int(k) < kWorstPlaces; ++k) {
    const int c = ranked[k].second;
    out.worst.push_back(ThinnedPlace{r.curves[c].nodes.front(), useOf.at(c), targetTotal(r, c),
                                     achievedTotal(r, c), r.requested[c].count,
                                     r.curves[c].layerCount()});
  }
  return out;
}

std::string toJson(const LayerReport& report) { return toObject(report).dump(2) + "\n"; }

std::string addLayersToJson(const std::string& reportJson, const LayerReport& report) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(reportJson);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::Internal, std::string("the report is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error(ErrorKind::Internal, "the report is not a JSON object");
  j["layers"] = toObject(report);
  return j.dump(2) + "\n";
}

std::string addLayerFailureToJson(const std::string& reportJson, const std::string& why) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(reportJson);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::Internal, std::string("the report is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error(ErrorKind::Internal, "the report is not a JSON object");
  j["layers"] = {{"status", "failed"}, {"reason", why}};
  return j.dump(2) + "\n";
}

std::string toText(const LayerReport& r) {
  const std::string within = "first within " + percent(r.tolerance);
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"face", "side", "tris", "first req", "first min/med/max", "total req",
                  "total min/med/max", "layers req", "layers min/med/max", "coverage",
                  "thinned", "curves/vertex min/mean/max", within});
  for (const FaceLayerReport& f : r.faces)
    rows.push_back({f.name, f.use.side > 0 ? "+1" : "-1", std::to_string(f.triangles),
                    fmt(f.requestedFirst), slashed(f.first.min, f.first.median, f.first.max),
                    fmt(f.requestedTotal), slashed(f.total.min, f.total.median, f.total.max),
                    fmt(f.requestedCount), slashed(f.count.min, f.count.median, f.count.max),
                    percent(f.coverage), percent(f.thinnedShare),
                    slashed(f.curvesPerVertex.min, f.curvesPerVertex.mean, f.curvesPerVertex.max),
                    percent(f.firstHeightShare) + " (" + std::to_string(f.wallNodesWithinTolerance) +
                        "/" + std::to_string(f.wallNodes) + ")"});
  std::vector<size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());

  std::string out = "layers: " + std::to_string(r.faces.size()) + " layered face use" +
                    (r.faces.size() == 1 ? ", " : "s, ") +
                    std::to_string(r.layeredTriangles) + " triangles, " +
                    std::to_string(r.prisms) + " prisms, " + std::to_string(r.layerTets) +
                    " layer tets\n";
  for (const auto& row : rows) {
    std::string line = "  ";
    for (size_t k = 0; k < row.size(); ++k) {
      // Names left-aligned, numbers right-aligned so that their digits line up.
      const std::string pad(width[k] - row[k].size(), ' ');
      line += k == 0 ? row[k] + pad : pad + row[k];
      if (k + 1 < row.size()) line += "  ";
    }
    out += line + "\n";
  }
  const LayerCounts& c = r.counts;
  out += "  totals: coverage " + percent(r.coverage) + ", thinned " + percent(r.thinnedShare) +
         ", wall nodes with the first height within " +
         percent(r.tolerance) + " of the request: " + percent(r.firstHeightShare) + " (" +
         std::to_string(r.wallNodesWithinTolerance) + " of " + std::to_string(r.wallNodes) + ")\n";
  out += "  growth curves: " + std::to_string(c.growthCurves) + " (" +
         std::to_string(c.blendCurves) + " blend curves); blends: " +
         std::to_string(c.edgeBlends) + " edge, " + std::to_string(c.vertexBlends) + " vertex, " +
         std::to_string(c.blendTriangles) + " blend triangles; transitions: " +
         std::to_string(c.transitionCells) + " cells (" + std::to_string(c.transitionsTypeI) + " of type I, " +
         std::to_string(c.transitionsTypeII) + " of type II)\n";
  const CollisionRepairStats& k = r.collisions;
  out += "  collisions: " + std::to_string(k.firstPairs) + " pairs of the " +
         std::to_string(k.checkedFaces) + " exposed faces and " + std::to_string(k.flatTops) +
         " flat tops at first, " + std::to_string(k.foldedTops) + " folded tops, cleared in " +
         std::to_string(k.rounds) + " rounds (" + std::to_string(k.recheckedFaces) +
         " faces re-checked locally; " + std::to_string(k.passes) +
         " passes alternating with the validity repair)\n";
  out += "  repairs: " + std::to_string(c.smoothedCurves) + " smoothed, " +
         std::to_string(c.shrunkCurves) + " shrunk, " + std::to_string(c.prunedCurves) +
         " pruned, " + std::to_string(c.endedCurves) + " ended curves; " +
         std::to_string(c.thinnedCurves) + " thinned to fit the gap to the opposite wall, " +
         std::to_string(c.convergedCurves) + " below converging neighbours, " +
         std::to_string(c.collisionCurves) + " lowered where exposed faces met or came close\n";
  for (const JunctionReport& row : r.junctions) {
    std::string where = row.edge >= 0 ? "edge " + std::to_string(row.edge) : "model vertices";
    std::string line = "  junction " + where + " / face " + std::to_string(row.face) + ": " +
                       std::to_string(row.byCheck[size_t(JunctionCheck::Accepted)]) + " of " +
                       std::to_string(row.curves) + " curves on the face";
    for (int i = 1; i < kJunctionChecks; ++i)
      if (row.byCheck[size_t(i)])
        line += ", " + std::to_string(row.byCheck[size_t(i)]) +
                (JunctionCheck(i) == JunctionCheck::WideAngle ? " interior: " : " ended: ") +
                nameOf(JunctionCheck(i));
    line += "; first height within " + percent(r.tolerance) + " at " +
            std::to_string(row.wallNodesWithinTolerance) + " of " + std::to_string(row.wallNodes) +
            " wall nodes\n";
    out += line;
  }
  for (const auto& [face, why] : r.peeledFaces)
    out += "  peeled: face " + std::to_string(face) + " (" + why + "): its layers end there\n";
  if (r.fillRefinedVertices > 0)
    out += "  fill refinement: the surface meshed finer (down to " + fmt(r.fillRefinedSize) +
           ") around " + std::to_string(r.fillRefinedVertices) +
           " wall vertices whose layers leave the fill a thin slab\n";
  if (!r.worst.empty()) {
    const ThinnedPlace& p = r.worst.front();
    char line[240];
    std::snprintf(line, sizeof line,
                  "  thinnest: total %s of %s (%d of %d layers) at (%.6g, %.6g, %.6g) on face %d; "
                  "%zu places in the JSON report\n",
                  fmt(p.total).c_str(), fmt(p.targetTotal).c_str(), p.count, p.requestedCount,
                  p.point.x(), p.point.y(), p.point.z(), p.use.face, r.worst.size());
    out += line;
  }
  return out;
}

}  // namespace galm::layers
