#include "common/Thresholds.h"
#include "thin/Thicken.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/Error.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "thin/OppositeMatching.h"
#include "thin/StarVertices.h"
#include "thin/ThinTopology.h"
#include "volume/VertexImprovement.h"

namespace galm::thin {

using mesh::Entity;
using mesh::Topo;

namespace {

OppositeOptions searchOptions(const ThickenOptions& o) {
  OppositeOptions s;
  s.through = o.through;
  s.alphaDeg = o.alphaDeg;
  s.faces = o.faces;
  return s;
}

}  // namespace

int repairParameters(mesh::Mesh& mesh, const model::Model& model) {
  int repaired = 0;
  std::vector<char> done(mesh.capacity(Topo::Vertex), 0);
  for (Entity seed : mesh.entities(0)) {
    EntityId on = mesh.classification(seed);
    if (done[seed.index] || (on.dim != 1 && on.dim != 2)) continue;
    // Breadth-first over the vertices on the same model entity, each projection starting
    // from its parent's parameters (fast and on the right sheet of a periodic face).
    std::vector<std::pair<Entity, std::optional<Vec2>>> queue{{seed, std::nullopt}};
    done[seed.index] = 1;
    for (size_t i = 0; i < queue.size(); ++i) {
      auto [v, guess] = queue[i];
      const Vec3& x = mesh.point(v);
      Vec2 uv = mesh.param(v);
      Vec3 at = on.dim == 2 ? model.facePoint(on.tag, uv) : model.edgePoint(on.tag, uv.x());
      if (!((at - x).norm() <= model.tolerance(on))) {  // off the entity by more than its tolerance
        model::ClosestPoint c = on.dim == 2 ? model.closestPointOnFace(on.tag, x, guess)
                                            : model.closestPointOnEdge(on.tag, x);
        mesh.setPoint(v, x, c.param);
        uv = c.param;
        ++repaired;
      }
      for (Entity e : mesh.up(v)) {
        Entity j = mesh.down(e, 0) == v ? mesh.down(e, 1) : mesh.down(e, 0);
        if (done[j.index] || mesh.classification(j) != on) continue;
        done[j.index] = 1;
        queue.push_back({j, uv});
      }
    }
  }
  return repaired;
}

ThicknessStats measureThickness(const mesh::Mesh& mesh, const model::Model& model,
                                const ThickenOptions& options, OppositeSearch* searchOut) {
  OppositeSearch search = findOppositeVertices(mesh, model, searchOptions(options));
  ThicknessStats s;
  s.startVertices = int(search.vertices.size());
  s.withOpposite = search.withOpposite;
  s.deficient = search.deficient;
  s.minThrough = search.minThrough;
  std::vector<double> worst;
  for (Entity t : mesh.entities(3)) {
    if (t.topo != Topo::Tet) continue;
    mesh::EntityList v = mesh.vertices(t);
    worst.push_back(mesh::tetMaxDihedralAngle(mesh.point(v[0]), mesh.point(v[1]),
                                              mesh.point(v[2]), mesh.point(v[3])));
  }
  s.tets = int(worst.size());
  if (!worst.empty()) {
    std::sort(worst.begin(), worst.end());
    s.maxDihedral = worst.back();
    s.p999Dihedral = worst[std::min(worst.size() - 1, size_t(0.999 * double(worst.size())))];
    s.fractionUnder170 =
        double(std::lower_bound(worst.begin(), worst.end(), kFillMaxDihedralDeg) - worst.begin()) /
        double(worst.size());
  }
  if (searchOut) *searchOut = std::move(search);
  return s;
}

namespace {

// Why a deficient path is left: its region's, then its column's, else the walls' meshes.
std::string reasonFor(const OppositeVertex& ov, const mesh::Mesh& mesh, const ThickenReport& report) {
  std::string out;
  std::set<int> regions;
  for (Entity t : tetsAround(mesh, ov.vertex)) regions.insert(mesh.classification(t).tag);
  for (const BodyRemesh& b : report.bodies)
    if (regions.count(b.region) && !b.remeshed)
      out = "region " + std::to_string(b.region) + " was not rebuilt whole (" + b.reason + "); ";
  if (report.columnsBesideLayers)
    return out + "the column method is not run in a mesh with boundary layers (it would change their tets)";
  auto it = report.refinement.columnReason.find(ov.vertex.index);
  if (it != report.refinement.columnReason.end()) return out + "its column: " + it->second;
  return out + "no column: the opposite vertices of its triangles make no face of the opposite "
               "wall (the walls are meshed differently here)";
}

// The column method on what the thin bodies left. It changes the mesh in place and must
// not leave it worse than it was (more deficient paths, or flatter tets where it could not
// finish): then it is undone from a copy.
void refineColumns(mesh::Mesh& mesh, const model::Model& model, const ThickenOptions& options,
                   OppositeSearch& search, const StackOptions& stack, ThickenReport& report,
                   const Logger& log) {
  const bool remeshed = std::any_of(report.bodies.begin(), report.bodies.end(),
                                    [](const BodyRemesh& b) { return b.remeshed; });
  ThicknessStats before = remeshed ? measureThickness(mesh, model, options) : report.before;
  mesh::Mesh saved = mesh;
  // 12.2.5: star centres go first (they change the paths around them), then 12.2.4's V.
  const int stars = collapseStarVertices(mesh, search, options.through);
  if (stars > 0) search = findOppositeVertices(mesh, model, searchOptions(options));
  const int matched = splitForOppositeEdges(mesh, model, search, options.through);
  report.refinement = refineThroughThickness(mesh, model, search, stack);
  report.refinement.matchingSplits = matched;
  report.refinement.starVertices = stars;
  if (stars == 0 && matched == 0 && report.refinement.splitEdges == 0) return;
  // A local modification that leaves the mesh invalid (an edge of a model face with a
  // third triangle, seen on an assembly's bracket) undoes the whole method: a valid mesh
  // with deficient paths is reported as such, an invalid one is never kept.
  if (const mesh::VerifyReport verified = mesh::verify(mesh); !verified.ok()) {
    mesh = std::move(saved);
    report.refinement.undone = true;
    const std::string first = verified.summary().substr(0, verified.summary().find('\n'));
    log.warn("thicken: the column method left the mesh invalid (" + first + "); undone");
    return;
  }
  ThicknessStats now = measureThickness(mesh, model, options);
  const double limit = std::max(kFillMaxDihedralDeg, before.p999Dihedral);
  if (now.deficient > before.deficient || now.p999Dihedral > limit ||
      now.maxDihedral > std::max(kFlatDihedralDeg, before.maxDihedral)) {
    mesh = std::move(saved);
    report.refinement.undone = true;
    log.info("thicken: the column method left " + std::to_string(now.deficient) +
             " deficient paths and a largest dihedral of " + std::to_string(now.maxDihedral) +
             " deg; undone");
  }
}

}  // namespace

namespace {

// Seconds since t0, as text for the progress lines.
std::string secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s";
}

// Regions thin everywhere rebuilt whole as columns of wedges (ch. 12); true if any was.
bool remeshBodies(mesh::Mesh& mesh, const model::Model& model, const ThickenOptions& options,
                  OppositeSearch& search, const std::set<int>& layered, ThickenReport& report,
                  const Logger& log) {
  report.bodies = remeshThinBodies(mesh, model, search, options.through,
                                   pathLevels(options.through, options.wallRatio),
                                   [&] { return findOppositeVertices(mesh, model, searchOptions(options)); },
                                   layered, options.scaleInvariant);
  bool remeshed = false;
  for (const BodyRemesh& b : report.bodies) {
    remeshed |= b.remeshed;
    log.info("thin body: region " + std::to_string(b.region) +
             (b.remeshed ? " rebuilt as " + std::to_string(b.columns) + " columns of " +
                               std::to_string(options.through) + " wedges"
                         : " kept (" + b.reason + ")"));
  }
  return remeshed;
}

// 13.2: swaps around the flattest tets, no swap shortening a path between the walls of a
// rebuilt body. Returns the mesh as it was, for undoSwapsIfWorse.
mesh::Mesh qualitySwaps(mesh::Mesh& mesh, const ThickenOptions& options, ThickenReport& report,
                        const Logger& log, std::chrono::steady_clock::time_point t0) {
  mesh::Mesh unswapped(mesh);
  WallDistances walls;
  for (const BodyRemesh& b : report.bodies)
    if (b.remeshed) {
      walls.addWall(mesh, {b.reference.begin(), b.reference.end()});
      walls.addWall(mesh, {b.opposite.begin(), b.opposite.end()});
    }
  std::function<bool(Entity, Entity)> allow;
  if (!walls.empty()) allow = [&](Entity u, Entity w) { return walls.keepsDistances(u, w); };
  report.quality = swapLargeDihedrals(mesh, options.swapAboveDeg, 3, allow);
  log.info("thin sections: " + std::to_string(report.quality.swaps) + " quality swaps around " +
           std::to_string(report.quality.candidates) + " tets over " +
           std::to_string(options.swapAboveDeg) + " deg, done at " + secondsSince(t0));
  return unswapped;
}

// The swaps are undone if they cut across the thickness or made the angles worse;
// `after` is the search of the mesh kept.
void undoSwapsIfWorse(mesh::Mesh& mesh, mesh::Mesh& unswapped, const model::Model& model,
                      const ThickenOptions& options, ThickenReport& report, OppositeSearch& after,
                      const Logger& log) {
  ThicknessStats without = measureThickness(unswapped, model, options, nullptr);
  // Kept if no path got shorter than N, the 99.9th percentile is no worse and no tet
  // passes 170 deg that did not before (the swaps improve the worst shape measure
  // around each edge, which may trade a degree at the maximum for the tail).
  if (report.after.deficient > without.deficient ||
      report.after.p999Dihedral > without.p999Dihedral ||
      report.after.maxDihedral > std::max(without.maxDihedral, kFillMaxDihedralDeg)) {
    mesh = std::move(unswapped);
    report.quality.undone = true;
    const int swappedDeficient = report.after.deficient;
    report.after = measureThickness(mesh, model, options, &after);
    log.info("thin sections: the quality swaps left " + std::to_string(swappedDeficient) +
             " deficient paths (against " + std::to_string(without.deficient) +
             "), or worse angles; undone");
  }
}

// 13.2's smoothing: interior vertices of tets over 170 degrees move to the best place for
// their star. It changes no edge, so no path through the thickness gets shorter.
void smoothLargeDihedrals(mesh::Mesh& mesh, const model::Model& model, const ThickenOptions& options,
                          ThickenReport& report, OppositeSearch& after, const Logger& log) {
  volume::VertexImprovementOptions smooth;
  smooth.minLargeDihedralToFixDeg = kFillMaxDihedralDeg;
  smooth.insertVertices = false;
  smooth.isFixed = options.isFixed;
  volume::VertexImprovementStats s = volume::improveByVertices(mesh, smooth);
  report.quality.smoothed = s.moved;
  report.quality.over170 = s.bad;
  report.quality.over170Left = s.left;
  if (s.moved > 0) {
    mesh::VerifyReport smoothed = mesh::verify(mesh);
    if (!smoothed.ok())
      throw Error(ErrorKind::Meshing, "thicken: the smoothed mesh is not valid: " + smoothed.summary());
    report.after = measureThickness(mesh, model, options, &after);
    log.info("thin sections: " + std::to_string(s.moved) + " vertices smoothed around " +
             std::to_string(s.bad) + " tets over 170 deg (" + std::to_string(s.left) + " left)");
  }
}

// The paths still short of `through` edges, each with the reason it could not be refined.
void recordRemainingPaths(const mesh::Mesh& mesh, const ThickenOptions& options,
                          const OppositeSearch& after, ThickenReport& report) {
  for (const OppositeVertex& ov : after.vertices) {
    if (!ov.deficient(options.through)) continue;
    RemainingPath r;
    r.vertex = ov.vertex.index;
    r.point = mesh.point(ov.vertex);
    r.face = ov.face;
    r.shortest = ov.shortest;
    r.vertexOn = mesh.classification(ov.vertex);
    r.pathOn = ov.pathEntity;
    r.reason = reasonFor(ov, mesh, report);
    if (report.refinement.undone)
      r.reason += " (the column method was undone here: it would have left the mesh worse)";
    report.remaining.push_back(r);
  }
}

}  // namespace

ThickenReport thicken(mesh::Mesh& mesh, const model::Model& model, const ThickenOptions& options,
                      const Logger& log) {
  auto t0 = std::chrono::steady_clock::now();
  ThickenReport report;
  report.through = options.through;
  int repaired = repairParameters(mesh, model);
  if (repaired > 0)
    log.info("thin sections: " + std::to_string(repaired) +
             " boundary vertices had no valid parameters on their model entity (set again)");
  OppositeSearch search;
  report.before = measureThickness(mesh, model, options, &search);
  auto since = [t0] { return secondsSince(t0); };
  log.info("thin sections: search done at " + since());
  log.info("thin sections: " + std::to_string(report.before.withOpposite) + " of " +
           std::to_string(report.before.startVertices) + " boundary vertices have an opposite vertex, " +
           std::to_string(report.before.deficient) + " deficient paths (fewer than " +
           std::to_string(options.through) + " edges)");
  std::set<int> layered;  // regions with boundary-layer tets: they keep all of them
  if (options.isFixed)
    for (Entity t : mesh.entities(3))
      if (options.isFixed(t)) layered.insert(mesh.classification(t).tag);
  // Regions thin everywhere are rebuilt whole; the columns of the others are refined in
  // place (a fresh search: the mesh changed).
  const bool remeshed = remeshBodies(mesh, model, options, search, layered, report, log);
  log.info("thin bodies done at " + since());
  if (remeshed) search = findOppositeVertices(mesh, model, searchOptions(options));
  // (The column method and the swaps change tets anywhere: not beside boundary layers.)
  if (search.deficient > 0 && layered.empty()) {
    StackOptions stack;
    stack.through = options.through;
    stack.wallRatio = options.wallRatio;
    refineColumns(mesh, model, options, search, stack, report, log);
  } else if (search.deficient > 0) {
    report.columnsBesideLayers = true;
    log.info("thin sections: the column method is not run in a mesh with boundary layers");
  }
  // (Only on a mesh that was refined: a mesh with nothing to refine is left as it was.)
  const bool refined = remeshed || (report.refinement.rebuiltColumns > 0 && !report.refinement.undone);
  std::optional<mesh::Mesh> unswapped;
  if (options.swapAboveDeg < 180.0 && refined && layered.empty())
    unswapped = qualitySwaps(mesh, options, report, log, t0);
  mesh::VerifyReport verified = mesh::verify(mesh);
  if (!verified.ok())
    throw Error(ErrorKind::Meshing, "thicken: the refined mesh is not valid: " + verified.summary());
  OppositeSearch after;
  report.after = measureThickness(mesh, model, options, &after);
  if (report.quality.swaps > 0) undoSwapsIfWorse(mesh, *unswapped, model, options, report, after, log);
  if (refined) smoothLargeDihedrals(mesh, model, options, report, after, log);
  recordRemainingPaths(mesh, options, after, report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log.info("thicken: " + std::to_string(report.refinement.rebuiltColumns) + " columns rebuilt, " +
           std::to_string(report.after.deficient) + " deficient paths left, " +
           std::to_string(report.after.tets) + " tets");
  return report;
}

namespace {

nlohmann::json statsJson(const ThicknessStats& s) {
  return {{"startVertices", s.startVertices}, {"withOpposite", s.withOpposite},
          {"deficientPaths", s.deficient},    {"minThrough", s.minThrough},
          {"tets", s.tets},                   {"maxDihedralDeg", s.maxDihedral},
          {"p999DihedralDeg", s.p999Dihedral}, {"fractionUnder170", s.fractionUnder170}};
}

}  // namespace

std::string toJson(const ThickenReport& r) {
  nlohmann::json j;
  j["through"] = r.through;
  j["before"] = statsJson(r.before);
  j["after"] = statsJson(r.after);
  const StackResult& s = r.refinement;
  j["refinement"] = {{"candidateColumns", s.candidateColumns}, {"rebuiltColumns", s.rebuiltColumns},
                     {"splitEdges", s.splitEdges},           {"refusedSplits", s.refusedSplits},
                     {"matchingSplits", s.matchingSplits},   {"waves", s.waves},
                     {"starVertices", s.starVertices},       {"centroidSplits", s.centroidSplits},
                     {"undone", s.undone},
                     {"flippedQuads", s.flippedQuads},       {"constrainedColumns", s.constrainedColumns},
                     {"notWedgeColumns", s.notWedgeColumns}, {"cyclicColumns", s.cyclicColumns},
                     {"invalidColumns", s.invalidColumns}};
  nlohmann::json bodies = nlohmann::json::array();
  for (const BodyRemesh& b : r.bodies)
    bodies.push_back({{"region", b.region}, {"remeshed", b.remeshed}, {"reference", b.reference},
                      {"opposite", b.opposite}, {"sides", b.sides}, {"columns", b.columns},
                      {"imprintSplits", b.imprintSplits}, {"refilledTets", b.refilledTets},
                      {"reason", b.reason}});
  j["bodies"] = bodies;
  j["quality"] = {{"candidates", r.quality.candidates}, {"swaps", r.quality.swaps},
                  {"undone", r.quality.undone}, {"smoothed", r.quality.smoothed},
                  {"over170", r.quality.over170}, {"over170Left", r.quality.over170Left}};
  nlohmann::json rem = nlohmann::json::array();
  for (const RemainingPath& p : r.remaining)
    rem.push_back({{"vertex", p.vertex}, {"point", {p.point.x(), p.point.y(), p.point.z()}},
                   {"face", p.face}, {"shortest", p.shortest}, {"reason", p.reason}});
  j["remaining"] = rem;
  j["seconds"] = r.seconds;
  return j.dump(2);
}

std::string toText(const ThickenReport& r) {
  std::ostringstream o;
  auto line = [&](const char* name, const ThicknessStats& s) {
    o << name << ": " << s.tets << " tets; " << s.withOpposite << " of " << s.startVertices
      << " boundary vertices with an opposite vertex, " << s.deficient
      << " deficient paths, fewest edges through " << s.minThrough << "; largest dihedral "
      << s.maxDihedral << " deg, 99.9% under " << s.p999Dihedral << " deg\n";
  };
  line("before", r.before);
  line("after", r.after);
  for (const BodyRemesh& b : r.bodies)
    o << "region " << b.region << ": "
      << (b.remeshed ? "thin everywhere, rebuilt as " + std::to_string(b.columns) +
                           " columns of stacked wedges (" + std::to_string(b.imprintSplits) +
                           " imprint splits" +
                           (b.refilledTets > 0 ? ", " + std::to_string(b.refilledTets) +
                                                     " tets of neighbouring regions filled again"
                                               : std::string()) +
                           ")"
                     : "not rebuilt whole (" + b.reason + ")")
      << "\n";
  const StackResult& s = r.refinement;
  o << "refinement: " << s.rebuiltColumns << " of " << s.candidateColumns
    << " columns rebuilt as stacked wedges; " << s.splitEdges << " edge splits ("
    << s.refusedSplits << " refused), " << s.matchingSplits << " V matching splits, "
    << s.starVertices << " star centres collapsed, " << s.flippedQuads
    << " quads flipped, " << s.centroidSplits << " columns split at their centroids; left as split: "
    << s.constrainedColumns << " constrained, " << s.notWedgeColumns << " not wedges, "
    << s.cyclicColumns << " cyclic, " << s.invalidColumns << " invalid\n";
  o << "quality swaps: " << r.quality.swaps << " around " << r.quality.candidates
    << " tets over the threshold" << (r.quality.undone ? " (undone: more deficient paths or worse angles)" : "")
    << "; smoothing moved " << r.quality.smoothed << " vertices, tets over 170 deg "
    << r.quality.over170 << " -> " << r.quality.over170Left << "\n";
  for (size_t i = 0; i < r.remaining.size() && i < 10; ++i) {
    const RemainingPath& p = r.remaining[i];
    o << "  deficient: vertex " << p.vertex << " at (" << p.point.x() << ", " << p.point.y()
      << ", " << p.point.z() << ") on face " << p.face << ", " << p.shortest << " edges: "
      << p.reason << "\n";
  }
  if (r.remaining.size() > 10) o << "  ... " << r.remaining.size() - 10 << " more in the JSON report\n";
  return o.str();
}

}  // namespace galm::thin
