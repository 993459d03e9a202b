#include "driver/ThinPasses.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/Error.h"
#include "driver/MeshingPass.h"
#include "driver/ThinCut.h"
#include "driver/ThinWallLayers.h"
#include "layers/FillSizing.h"
#include "mesh/Verify.h"
#include "thin/PathSplits.h"

namespace galm::driver {

std::map<int, std::set<int>> thicknessFaces(const attrib::AttributeSet& attributes, const model::Model& model) {
  std::map<int, std::set<int>> out;
  for (const attrib::ThicknessRequest& r : attributes.thickness()) {
    if (r.entity.dim == 2) out[r.elements].insert(r.entity.tag);
    if (r.entity.dim == 3)
      for (FaceUse u : model.usesOfRegion(r.entity.tag)) out[r.elements].insert(u.face);
  }
  return out;
}

int deficientPaths(const PipelineResult& result) {
  int n = 0;
  for (const thin::ThickenReport& r : result.thickness) n += r.after.deficient;
  return n;
}

namespace {

// Where thin-wall layers meet at junctions and corners, the layer stage lowers them to keep
// their cells under the dihedral bound, and paths there stay one or two edges short. Splits
// along those paths (PathSplits.h), through the thin-wall layers' tets and the fill's, on
// the model's faces and edges too; never through boundary layers the user asked for. Then
// the measures and the paths left again. Returns what the splits did, per report.
std::vector<thin::PathSplitStats> splitPathsLeft(const model::Model& model, const PipelineOptions& options,
                                                 PipelineResult& laid, const Logger& log) {
  std::set<int> userLayered;  // regions with boundary layers of the attribute file's
  for (int f = 0; f < model.count(2); ++f)
    for (int side : {-1, +1})
      if (options.attributes->layersOf(FaceUse{f, side}))
        if (auto r = model.regionOf(FaceUse{f, side})) userLayered.insert(*r);
  const std::map<int, std::set<int>> facesFor = thicknessFaces(*options.attributes, model);
  std::vector<thin::PathSplitStats> done(laid.thickness.size());
  for (size_t i = 0; i < laid.thickness.size(); ++i) {
    thin::ThickenReport& r = laid.thickness[i];
    if (r.after.deficient == 0 || !facesFor.count(r.through)) continue;
    thin::ThickenOptions to;
    to.through = r.through;
    to.scaleInvariant = options.volume.scaleInvariant;
    to.faces.assign(facesFor.at(r.through).begin(), facesFor.at(r.through).end());
    thin::OppositeOptions so;
    so.through = to.through;
    so.faces = to.faces;
    thin::PathSplitOptions po;
    po.onBoundary = true;
    po.maxDihedralDeg = options.thinWalls.maxDihedralDeg;
    po.tetValues = &laid.layerOfTet;
    po.isFixed = [&](mesh::Entity t) {
      return size_t(t.index) < laid.layerOfTet.size() && laid.layerOfTet[size_t(t.index)] >= 0 &&
             userLayered.count(laid.mesh.classification(t).tag) > 0;
    };
    StageTimer timer(log, "path splits");
    const thin::PathSplitStats splits = thin::splitDeficientPaths(laid.mesh, model, so, po);
    const mesh::VerifyReport verified = mesh::verify(laid.mesh);
    if (!verified.ok()) throwMeshing("the splits along deficient paths left an invalid mesh: " + verified.summary());
    r.pathSplits = splits.splits;
    thin::OppositeSearch after;
    r.after = thin::measureThickness(laid.mesh, model, to, &after);
    r.remaining.clear();
    for (const thin::OppositeVertex& ov : after.vertices) {
      if (!ov.deficient(to.through)) continue;
      thin::RemainingPath p;
      p.vertex = ov.vertex.index;
      p.point = laid.mesh.point(ov.vertex);
      p.face = ov.face;
      p.shortest = ov.shortest;
      p.vertexOn = laid.mesh.classification(ov.vertex);
      p.pathOn = ov.pathEntity;
      r.remaining.push_back(std::move(p));
    }
    done[i] = splits;
    timer.done(std::to_string(splits.splits) + " edges split along deficient paths in " +
               std::to_string(splits.rounds) + " rounds, " + std::to_string(r.after.deficient) + " left");
  }
  if (std::any_of(done.begin(), done.end(), [](const thin::PathSplitStats& d) { return d.splits > 0; }))
    checkStage(model, laid, log);
  return done;
}

// Thin walls inside thick regions, grown as layers (ThinWallLayers.h): after the passes on
// the model, the face uses whose paths are still deficient grow thin-wall layers and the
// model is meshed again. The new mesh stays only if it leaves fewer deficient paths.
// Returns true if it stayed.
bool layThinWalls(const model::Model& model, const PipelineOptions& options, PipelineResult& result,
                  const Logger& log) {
  if (!options.attributes || options.attributes->thickness().empty() || !options.fillVolume) return false;
  const int deficient = deficientPaths(result);
  if (deficient == 0) return false;
  std::set<int> rebuilt;  // regions rebuilt whole: their stacked wedges stay
  for (const thin::ThickenReport& r : result.thickness)
    for (const thin::BodyRemesh& b : r.bodies)
      if (b.remeshed) rebuilt.insert(b.region);
  const std::map<int, std::set<int>> facesFor = thicknessFaces(*options.attributes, model);
  ThinWalls all;                  // the walls of every request (the most elements where several ask)
  int walls = 0;
  for (const auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;
    const ThinWallOptions& wallOptions = options.thinWalls;
    const std::vector<int> list(faces.begin(), faces.end());
    ThinWalls found = findThinWalls(result.mesh, model, list, elements, rebuilt, wallOptions);
    // A body rebuilt whole next to a region that grows thin-wall layers could not be
    // rebuilt again (its rebuild would re-make the faces those layers stand on or beside):
    // it grows layers too.
    // So does a body still deficient after its rebuild: thin in two directions (a short
    // ring, a narrow rib), its stacked wedges run one way only.
    std::set<int> layeredRegions, keep = rebuilt;
    for (const auto& [u, stack] : found.stacks) layeredRegions.insert(*model.regionOf(u));
    for (int r : rebuilt)
      for (FaceUse u : model.usesOfRegion(r))
        if (auto other = model.regionOf(FaceUse{u.face, -u.side}); other && layeredRegions.count(*other))
          keep.erase(r);
    for (const thin::ThickenReport& rep : result.thickness)
      if (rep.through == elements)
        for (const thin::RemainingPath& p : rep.remaining)
          for (int side : {-1, +1})
            if (auto region = model.regionOf(FaceUse{p.face, side})) keep.erase(*region);
    if (keep.size() < rebuilt.size()) {
      log.info("thin walls: " + std::to_string(rebuilt.size() - keep.size()) +
               " region(s) rebuilt whole touch regions with thin walls or are still deficient: they grow "
               "thin-wall layers instead");
      std::set<int> thin;
      std::set_difference(rebuilt.begin(), rebuilt.end(), keep.begin(), keep.end(), std::inserter(thin, thin.end()));
      found = findThinWalls(result.mesh, model, list, elements, keep, wallOptions, thin);
    }
    for (const std::string& n : found.notes) log.info("thin walls: " + n);
    for (const auto& [u, stack] : found.stacks) {
      auto [it, fresh] = all.stacks.try_emplace(u, stack);
      if (!fresh && stack.elements > it->second.elements) it->second = stack;
      if (auto t = found.thickness.find(u); t != found.thickness.end()) all.thickness[u] = t->second;
    }
    for (auto [f, h] : found.stripSizes) {
      auto [it, fresh] = all.stripSizes.try_emplace(f, h);
      if (!fresh) it->second = std::min(it->second, h);
    }
    for (const auto& [g, ending] : found.endWalls) all.endWalls[g].insert(ending.begin(), ending.end());
    for (const auto& [f, samples] : found.endSections) {
      auto& [points, sizes] = all.endSections[f];
      points.insert(points.end(), samples.first.begin(), samples.first.end());
      sizes.insert(sizes.end(), samples.second.begin(), samples.second.end());
    }
    all.junctionUses.insert(found.junctionUses.begin(), found.junctionUses.end());
  }
  if (all.stacks.empty()) return false;
  walls = int(all.stacks.size() - all.junctionUses.size());
  const std::vector<double> faceSize = meanEdgeLengthOnFaces(result.mesh, model);
  const layers::LayerSpecSource specs = thinWallSpecs(all, faceSize);
  log.info("thin walls: " + std::to_string(walls) + " face use(s) with deficient paths grow thin-wall layers (" +
           std::to_string(deficient) + " deficient paths), and " + std::to_string(all.junctionUses.size()) +
           " face use(s) beside them grow theirs" + [&] {
             std::string list;
             int shown = 0;
             for (FaceUse u : all.junctionUses)
               if (shown++ < 8) list += (list.empty() ? " (faces " : ", ") + std::to_string(u.face);
             return list.empty() ? list : list + (shown > 8 ? ", ...)" : ")");
           }() + ": meshing again");
  PipelineResult laid;
  laid.surface = result.surface;
  // The side strips meshed finer (what the user's size cannot give across a thin wall).
  int refinedStrips = 0;
  for (auto [f, h] : all.stripSizes)
    if (h < faceSize[size_t(f)] / 1.5) {
      auto [it, fresh] = laid.surface.faceSizes.try_emplace(f, h);
      if (!fresh) it->second = std::min(it->second, h);
      ++refinedStrips;
    }
  if (refinedStrips > 0)
    log.info("thin walls: " + std::to_string(refinedStrips) + " side strip(s) of thin walls meshed finer, with " +
             "a triangle per element through the wall");
  // The faces where thin walls end, meshed finer at the walls' end sections, graded back to
  // the mesh size around them.
  if (!all.endSections.empty()) {
    const double ceiling = *std::max_element(faceSize.begin(), faceSize.end());
    struct EndFields {
      std::map<int, layers::FillSizes> face, wall;  // end face -> its field on it, on the walls
      std::map<int, std::set<int>> walls;           // wall face -> the end faces it ends on
    };
    auto ends = std::make_shared<EndFields>();
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto& [f, samples] : all.endSections) {
      smallest = std::min(smallest, *std::min_element(samples.second.begin(), samples.second.end()));
      ends->face.emplace(f, layers::FillSizes(samples.first, samples.second, options.thinWalls.endGrading, ceiling));
      ends->wall.emplace(f, layers::FillSizes(samples.first, samples.second, options.thinWalls.endWallGrading,
                                              ceiling));
    }
    ends->walls = all.endWalls;
    laid.surface.faceCapAt = [ends](int face, const Vec3& p) {
      double h = std::numeric_limits<double>::infinity();
      if (auto it = ends->face.find(face); it != ends->face.end()) h = it->second.at(p);
      if (auto it = ends->walls.find(face); it != ends->walls.end())
        for (int f : it->second) h = std::min(h, ends->wall.at(f).at(p));
      return h;
    };
    char line[200];
    std::snprintf(line, sizeof line,
                  "thin walls: %d face(s) where thin walls end meshed finer at the walls' end sections, with a "
                  "triangle per element through the wall (down to %.4g)",
                  int(all.endSections.size()), smallest);
    log.info(line);
  }
  laid.refinements = result.refinements;
  try {
    // The layer cells of this pass are held to the thin sections' dihedral bound (boundary
    // layers grown in the same pass too: one layer stage grows both).
    PipelineOptions thinOptions = options;
    double& bound = thinOptions.layers.prisms.maxDihedralDeg;
    bound = std::min(bound, options.thinWalls.maxDihedralDeg);
    runMeshingPass(model, thinOptions, laid, log, specs);
  } catch (const Error& e) {
    log.warn("thin walls: " + std::string(e.what()) + "; keeping the mesh without thin-wall layers");
    return false;
  }
  std::vector<thin::PathSplitStats> splits;
  try {
    splits = splitPathsLeft(model, options, laid, log);
  } catch (const Error& e) {
    log.warn("thin walls: " + std::string(e.what()) + "; keeping the mesh without thin-wall layers");
    return false;
  }
  int left = 0;
  for (const thin::ThickenReport& r : laid.thickness) left += r.after.deficient;
  if (left >= deficient) {
    log.info("thin walls: thin-wall layers leave " + std::to_string(left) + " deficient paths, against " +
             std::to_string(deficient) + " without: keeping the mesh without them");
    return false;
  }
  for (size_t i = 0; i < laid.thickness.size(); ++i) {
    thin::ThickenReport& r = laid.thickness[i];
    for (const thin::ThickenReport& first : result.thickness)
      if (first.through == r.through) r.before = first.before;
    // Why paths are left: the column method and the body rebuild do not run beside layers,
    // so the thickenning's own reasons say nothing here.
    for (thin::RemainingPath& p : r.remaining) {
      bool grows = false;
      for (int side : {-1, +1}) grows = grows || all.stacks.count(FaceUse{p.face, side});
      p.reason = thinWallReason(p, grows, splits[i], options.thinWalls.maxDihedralDeg);
    }
  }
  laid.thinWallUses = walls;
  laid.thinWallEndFaces = int(all.endSections.size());
  result = std::move(laid);
  return true;
}

// Thin walls inside thick regions (ThinCut.h): after the passes on the model, the walls
// whose paths are still deficient are cut out of their regions, the cut model is meshed
// and thickened, and its mesh classified back on the model. Without any cut, or where the
// cut model's mesh fails, the first result stays (with its deficient paths reported).
void cutThinWalls(const model::Model& model, const PipelineOptions& options,
                  PipelineResult& result, const Logger& log) {
  if (!options.attributes || options.attributes->thickness().empty() || !options.fillVolume) return;
  int deficient = 0;
  for (const thin::ThickenReport& r : result.thickness) deficient += r.after.deficient;
  if (deficient == 0) return;
  if (std::any_of(result.layerOfTet.begin(), result.layerOfTet.end(), [](int l) { return l >= 0; })) {
    log.info("thin walls: not cut out where the regions have boundary layers");
    return;
  }
  const std::map<int, std::set<int>> facesFor = thicknessFaces(*options.attributes, model);
  std::vector<WallCut> cuts;
  std::vector<std::string> notes;
  for (const auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;
    std::vector<WallCut> c = findWallCuts(result.mesh, model, {faces.begin(), faces.end()}, elements, notes);
    cuts.insert(cuts.end(), c.begin(), c.end());
  }
  for (const std::string& n : notes) log.info("thin walls: " + n);
  if (cuts.empty()) return;
  std::vector<model::RuledCut> pairs;
  std::set<int> walls, cutWalls;  // the walls cut out; with their opposite walls
  for (const WallCut& c : cuts) {
    pairs.push_back(model::RuledCut{c.edge, c.oppositeEdge, c.oppositePoints});
    walls.insert(c.face);
    cutWalls.insert(c.face);
    cutWalls.insert(c.oppositeFace);
  }
  std::optional<model::SplitModel> split;
  try {
    split = model::splitByRuledFaces(model, pairs);
  } catch (const Error& e) {
    log.warn("thin walls: " + std::string(e.what()) + "; their deficient paths stay");
    return;
  }
  for (const std::string& why : split->skipped) log.info("thin walls: " + why + ": that cut is skipped");
  log.info("thin walls: " + std::to_string(walls.size()) + " wall(s) cut out of their regions along " +
           std::to_string(pairs.size()) + " edge(s) (" + std::to_string(split->cutFaces) +
           " cut faces, " + std::to_string(split->model.count(3)) + " regions): meshing again");
  PipelineOptions o = options;
  o.attributes = nullptr;  // the sizes come mapped; the thickness requests are run below
  PipelineResult cut;
  cut.surface = surfaceOptionsOnCut(result.surface, *split);
  std::vector<thin::ThickenReport> reports;
  std::vector<mesh::Entity> onCuts;
  try {
    runMeshingPass(split->model, o, cut, log);
    for (const auto& [elements, faces] : facesFor) {
      if (elements < 2) continue;
      StageTimer timer(log, "thickness");
      thin::ThickenOptions to;
      to.through = elements;
      to.scaleInvariant = options.volume.scaleInvariant;
      for (int f = 0; f < split->model.count(2); ++f) {
        const EntityId on = split->origin[2][size_t(f)];
        if (on.dim == 2 && faces.count(on.tag)) to.faces.push_back(f);
      }
      thin::ThickenReport report = thin::thicken(cut.mesh, split->model, to, log);
      timer.done(std::to_string(report.after.deficient) + " deficient paths left on the cut model");
      reports.push_back(std::move(report));
    }
    // The vertices on the cut faces, before they become interior.
    for (mesh::Entity v : cut.mesh.entities(0)) {
      const EntityId on = cut.mesh.classification(v);
      if (on.dim >= 0 && on.dim < 3 && split->origin[size_t(on.dim)][size_t(on.tag)].dim == 3)
        onCuts.push_back(v);
    }
    classifyBack(cut.mesh, *split, model);
    const std::vector<std::string> problems = checkAgainstModel(cut.mesh, model);
    if (!problems.empty()) throwMeshing("the cut model's mesh fails its checks on the model: " + problems.front());
  } catch (const std::exception& e) {
    log.warn("thin walls: " + std::string(e.what()) + "; keeping the mesh without the cut");
    return;
  } catch (const std::string& what) {  // Gmsh's API throws its last error as a string
    log.warn("thin walls: meshing the cut model failed (Gmsh: " + what + "); keeping the mesh without the cut");
    return;
  } catch (...) {
    log.warn("thin walls: meshing the cut model failed; keeping the mesh without the cut");
    return;
  }
  // On the model itself the cut faces are gone: paths from one side's outline to the
  // other's may run through the thick part's tets beside them. Splits along those paths
  // (PathSplits.h), then the measures and the paths left; `before` stays the first pass's.
  size_t i = 0;
  for (const auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;
    thin::ThickenReport& r = reports[i++];
    thin::ThickenOptions to;
    to.through = elements;
    to.scaleInvariant = options.volume.scaleInvariant;
    to.faces.assign(faces.begin(), faces.end());
    // The walls rebuilt on the cut model, as faces of the model.
    std::set<int> rebuilt;
    for (const thin::BodyRemesh& b : r.bodies)
      if (b.remeshed)
        for (const std::vector<int>* side : {&b.reference, &b.opposite, &b.sides})
          for (int f : *side)
            if (split->origin[2][size_t(f)].dim == 2) rebuilt.insert(split->origin[2][size_t(f)].tag);
    // Only the paths that start near a cut face beside a rebuilt wall are split (within 2N
    // edges: the refilled tets beside it); elsewhere the splits would only spread.
    std::set<mesh::Entity> near;
    if (!rebuilt.empty()) {
      std::vector<mesh::Entity> frontier = onCuts;
      near.insert(onCuts.begin(), onCuts.end());
      for (int depth = 0; depth < 2 * elements; ++depth) {
        std::vector<mesh::Entity> next;
        for (mesh::Entity v : frontier)
          for (mesh::Entity e : cut.mesh.up(v)) {
            const mesh::Entity w = cut.mesh.down(e, 0) == v ? cut.mesh.down(e, 1) : cut.mesh.down(e, 0);
            if (near.insert(w).second) next.push_back(w);
          }
        frontier = std::move(next);
      }
    }
    thin::OppositeOptions so;
    so.through = elements;
    so.faces = to.faces;
    thin::PathSplitOptions po;
    po.include = [&near](mesh::Entity v) { return near.count(v) > 0; };
    po.onBoundary = true;  // outline paths may run along the model's faces beside the cut
    const thin::PathSplitStats splits =
        near.empty() ? thin::PathSplitStats{} : thin::splitDeficientPaths(cut.mesh, model, so, po);
    r.pathSplits = splits.splits;
    if (splits.splits > 0 || splits.left > 0)
      log.info("thin walls: " + std::to_string(splits.splits) + " edges split along paths beside the cuts in " +
               std::to_string(splits.rounds) + " rounds, " + std::to_string(splits.left) + " deficient paths left");
    thin::OppositeSearch after;
    r.after = thin::measureThickness(cut.mesh, model, to, &after);
    r.remaining.clear();
    for (const thin::OppositeVertex& ov : after.vertices) {
      if (!ov.deficient(elements)) continue;
      thin::RemainingPath p;
      p.vertex = ov.vertex.index;
      p.point = cut.mesh.point(ov.vertex);
      p.face = ov.face;
      p.shortest = ov.shortest;
      if (!cutWalls.count(ov.face) && !rebuilt.count(ov.face))
        p.reason = "its face is no wall cut out of its region (the log's `thin walls:` lines say why)";
      else if (!rebuilt.count(ov.face))
        p.reason = "its wall was cut out of its region but not rebuilt (the log's `thin body:` lines say why)";
      else if (splits.refused > 0)
        p.reason = "its path runs through tets beside the rebuilt wall, and splitting them would make tets over " +
                   attrib::formatNumber(thin::PathSplitOptions{}.maxDihedralDeg) + " degrees";
      else
        p.reason = "its path runs through tets beside the rebuilt wall, still short after " +
                   std::to_string(splits.rounds) + " rounds of splits";
      r.remaining.push_back(std::move(p));
    }
    for (thin::ThickenReport& first : result.thickness)
      if (first.through == elements) r.before = first.before;
  }
  if (std::any_of(reports.begin(), reports.end(), [](const thin::ThickenReport& r) { return r.pathSplits > 0; })) {
    try {
      checkStage(model, cut, log);
    } catch (const Error& e) {
      log.warn("thin walls: " + std::string(e.what()) + "; keeping the mesh without the cut");
      return;
    }
  }
  // Never worse: the cut stays only if it leaves fewer deficient paths.
  int left = 0;
  for (const thin::ThickenReport& r : reports) left += r.after.deficient;
  if (left >= deficient) {
    log.info("thin walls: the cut model leaves " + std::to_string(left) + " deficient paths, against " +
             std::to_string(deficient) + " without the cut: keeping the mesh without it");
    return;
  }
  result.mesh = std::move(cut.mesh);
  result.thickness = std::move(reports);
  result.layerOfTet.clear();
  result.thinCuts = int(pairs.size());
}

}  // namespace

void meshThinWalls(const model::Model& model, const PipelineOptions& options, PipelineResult& result,
                   const Logger& log) {
  if (!options.attributes || options.attributes->thickness().empty() || deficientPaths(result) == 0) return;
  // Grown as layers, or cut out along model edges where that closes them off; whichever
  // leaves fewer deficient paths, and where both leave as many, the one with the smaller
  // largest dihedral angle (a cut wall is rebuilt as stacked wedges between matched walls,
  // which the layers' tets at corners and junctions seldom match).
  PipelineResult isotropic = result;
  layThinWalls(model, options, result, log);
  cutThinWalls(model, options, isotropic, log);
  if (isotropic.thinCuts == 0) return;
  auto largestDihedral = [](const PipelineResult& r) {
    double worst = 0;
    for (const thin::ThickenReport& t : r.thickness) worst = std::max(worst, t.after.maxDihedral);
    return worst;
  };
  const int layered = deficientPaths(result), cut = deficientPaths(isotropic);
  if (cut < layered || (cut == layered && largestDihedral(isotropic) < largestDihedral(result))) {
    log.info("thin walls: the cut leaves " +
             std::string(cut < layered ? "fewer deficient paths" : "as many deficient paths and a smaller largest "
                                                                   "dihedral angle") +
             " than the thin-wall layers: keeping the cut");
    result = std::move(isotropic);
  }
}

}  // namespace galm::driver
