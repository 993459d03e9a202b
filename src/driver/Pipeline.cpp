#include "driver/Pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include "common/Check.h"
#include "common/Error.h"
#include "common/Predicates.h"
#include "driver/SurfaceCheck.h"
#include "driver/ThinCut.h"
#include "driver/ThinWallLayers.h"
#include "thin/PathSplits.h"
#include "layers/LayerGrowth.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"

namespace galm::driver {

namespace {

// The attribute file's thin-section requests (thesis ch. 10-14), after the volume fill:
// one thicken pass per requested element count, over the faces it names (a region request
// names the faces bounding the region).
void applyThicknessRequests(const model::Model& model, const PipelineOptions& options,
                            PipelineResult& result, const Logger& log) {
  if (!options.attributes || options.attributes->thickness().empty() || !options.fillVolume) return;
  // Boundary-layer tets stay as they are (thicken leaves their regions alone); afterwards
  // the layer index of every tet is found again by its vertices, as tets are renumbered.
  std::map<std::array<int, 4>, int> layerOfKey;
  auto key = [&](mesh::Entity t) {
    mesh::EntityList v = result.mesh.vertices(t);
    std::array<int, 4> k{v[0].index, v[1].index, v[2].index, v[3].index};
    std::sort(k.begin(), k.end());
    return k;
  };
  for (mesh::Entity t : result.mesh.entities(3))
    if (t.index < int(result.layerOfTet.size()) && result.layerOfTet[t.index] >= 0)
      layerOfKey[key(t)] = result.layerOfTet[t.index];
  std::map<int, std::set<int>> facesFor;  // elements -> faces
  for (const attrib::ThicknessRequest& r : options.attributes->thickness()) {
    if (r.entity.dim == 2) facesFor[r.elements].insert(r.entity.tag);
    if (r.entity.dim == 3)
      for (FaceUse u : model.usesOfRegion(r.entity.tag)) facesFor[r.elements].insert(u.face);
  }
  for (auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;  // one element through needs nothing
    StageTimer timer(log, "thickness");
    thin::ThickenOptions o;
    o.through = elements;
    o.faces.assign(faces.begin(), faces.end());
    if (!layerOfKey.empty())
      o.isFixed = [&](mesh::Entity t) { return layerOfKey.count(key(t)) > 0; };
    thin::ThickenReport report = thin::thicken(result.mesh, model, o, log);
    timer.done(std::to_string(report.after.deficient) + " deficient paths left (" +
               std::to_string(report.before.deficient) + " before), " +
               std::to_string(report.after.tets) + " tets");
    result.thickness.push_back(std::move(report));
  }
  if (layerOfKey.empty()) return;
  result.layerOfTet.assign(result.mesh.capacity(mesh::Topo::Tet), -1);
  int kept = 0;
  for (mesh::Entity t : result.mesh.entities(3))
    if (auto it = layerOfKey.find(key(t)); it != layerOfKey.end()) {
      result.layerOfTet[t.index] = it->second;
      ++kept;
    }
  GALM_CHECK(kept == int(layerOfKey.size()), "thickness requests changed boundary-layer tets");
}

}  // namespace


volume::FaceRegions faceRegionsOf(const model::Model& model) {
  volume::FaceRegions regions(model.count(2));
  for (int f = 0; f < model.count(2); ++f)
    for (int s = 0; s < 2; ++s) {
      auto r = model.regionOf(FaceUse{f, s == 0 ? -1 : +1});
      regions[f][s] = r ? *r : -1;
    }
  return regions;
}

std::vector<double> volumeDeviations(const mesh::Mesh& m, const model::Model& model) {
  std::vector<double> volume(model.count(3), 0.0);
  for (mesh::Entity r : m.entities(3)) {
    EntityId on = m.classification(r);
    if (on.dim != 3 || on.tag >= model.count(3)) continue;
    auto v = m.vertices(r);
    volume[on.tag] += tetVolume(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
  }
  std::vector<double> deviation(model.count(3), 0.0);
  for (int r = 0; r < model.count(3); ++r) {
    double cad = model.measure(EntityId{3, r});
    deviation[r] = cad != 0.0 ? (volume[r] - cad) / cad : 0.0;
  }
  return deviation;
}

std::vector<double> meanEdgeLengthOnFaces(const mesh::Mesh& m, const model::Model& model) {
  std::vector<double> sum(model.count(2), 0.0);
  std::vector<int> n(model.count(2), 0);
  for (mesh::Entity t : m.entities(2)) {
    EntityId on = m.classification(t);
    if (on.dim != 2) continue;
    auto v = m.vertices(t);
    for (int i = 0; i < 3; ++i) sum[on.tag] += (m.point(v[i]) - m.point(v[(i + 1) % 3])).norm();
    n[on.tag] += 3;
  }
  for (int f = 0; f < model.count(2); ++f) sum[f] = n[f] ? sum[f] / n[f] : 0.0;
  return sum;
}

namespace {

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * x);
  return buf;
}

}  // namespace

std::vector<std::string> checkAgainstModel(const mesh::Mesh& m, const model::Model& model) {
  std::vector<std::string> problems;
  mesh::VerifyReport report = mesh::verify(m);
  problems = report.problems;
  const auto regions = faceRegionsOf(model);
  std::vector<int> trianglesOnFace(model.count(2), 0);
  std::vector<int> tetsInRegion(model.count(3), 0);
  for (mesh::Entity r : m.entities(3)) {
    EntityId on = m.classification(r);
    if (on.dim == 3 && on.tag < model.count(3)) ++tetsInRegion[on.tag];
  }
  const bool volumeMesh = m.countDim(3) > 0;
  auto add = [&](std::string p) {
    if (problems.size() < 50) problems.push_back(std::move(p));
  };
  for (mesh::Entity t : m.entities(2)) {
    EntityId on = m.classification(t);
    if (on.dim != 2) {
      if (volumeMesh && m.up(t).size() != 2) add("an interior face has " + std::to_string(m.up(t).size()) + " tets");
      continue;
    }
    ++trianglesOnFace[on.tag];
    if (!volumeMesh) continue;
    std::multiset<int> want, got;
    for (int s = 0; s < 2; ++s)
      if (regions[on.tag][s] >= 0) want.insert(regions[on.tag][s]);
    for (mesh::Entity r : m.up(t)) got.insert(m.classification(r).tag);
    if (want != got)
      add("a triangle on model face " + std::to_string(on.tag) + " has " +
          std::to_string(got.size()) + " tets in the wrong regions (expected " +
          std::to_string(want.size()) + ")");
  }
  for (int f = 0; f < model.count(2); ++f)
    if (trianglesOnFace[f] == 0) add("model face " + std::to_string(f) + " has no triangles");
  if (volumeMesh)
    for (int r = 0; r < model.count(3); ++r)
      if (tetsInRegion[r] == 0) add("model region " + std::to_string(r) + " has no tets");
  return problems;
}

namespace {

// One pass of surface mesh, volume fill and checks with the surface options in `result`.
// The volume options with the model's closest-point query, so that the flat-triangle
// repair can split a model edge or face and put the new vertex on the CAD geometry.
volume::VolumeOptions volumeOptionsFor(const model::Model& model, volume::VolumeOptions o) {
  if (!o.flatTriangles.closestPoint)
    o.flatTriangles.closestPoint = [&model](EntityId on, const Vec3& x, Vec3& point, Vec2& param) {
      const model::ClosestPoint c =
          on.dim == 1 ? model.closestPointOnEdge(on.tag, x) : model.closestPointOnFace(on.tag, x);
      point = c.point;
      param = c.param;
      return true;
    };
  return o;
}

// The surface mesh with the options in `result`, faces whose triangles meet other faces'
// off the model edges meshed again at half size.
void meshSurfaces(const model::Model& model, const PipelineOptions& options,
                  PipelineResult& result, const Logger& log) {
  for (int attempt = 0;; ++attempt) {
    StageTimer timer(log, "surface");
    result.mesh = surface::meshSurface(model, result.surface, log);
    result.times.surface = timer.done(std::to_string(result.mesh.count(mesh::Topo::Vertex)) +
                                      " vertices, " +
                                      std::to_string(result.mesh.count(mesh::Topo::Triangle)) +
                                      " triangles");
    // Faces whose triangles meet other faces' triangles off the model edges: mesh them
    // again at half their edge length (coarse meshes of narrow faces do this).
    std::set<int> bad = facesWithIncompatibleTriangles(result.mesh);
    if (bad.empty()) break;
    if (attempt == options.maxRefinements) {
      std::string list;
      for (int f : bad) list += (list.empty() ? "" : ", ") + std::to_string(f);
      throwMeshing(model.sourceName() + ": the surface meshes of model faces " + list +
                   " touch each other off the model edges even after " +
                   std::to_string(attempt) + " refinements; try a smaller --size");
    }
    std::vector<double> h = meanEdgeLengthOnFaces(result.mesh, model);
    for (int f : bad)
      if (h[f] > 0) result.surface.faceSizes[f] = 0.5 * h[f];
    log.info("refine: the surface meshes of " + std::to_string(bad.size()) +
             " face(s) touch off the model edges: meshing them again at half size");
  }
}

// The total layer height asked for on a use at a point (nullopt: none, or a formula not
// valid there, which the layer stage reports).
layers::LayerTotalAt totalsOf(const layers::LayerSpecSource& specs) {
  return [specs](FaceUse use, const Vec3& x) -> std::optional<layers::LayerHeight> {
    try {
      const std::optional<attrib::LayerStack> s = specs(use, x);
      if (s && s->count > 0) return layers::LayerHeight(s->total, s->gapShare);
    } catch (const std::invalid_argument&) {
    }
    return std::nullopt;
  };
}

// `thinWalls`: the layers of thin walls (ThinWallLayers.h), on uses the attributes give none.
void runMeshingPass(const model::Model& model, const PipelineOptions& options,
                    PipelineResult& result, const Logger& log,
                    const layers::LayerSpecSource& thinWalls = {}) {
  meshSurfaces(model, options, result, log);
  // Boundary layers grow from the surface mesh; the volume fill then meshes the cavity
  // between their tops and the model faces without layers.
  layers::LayerSpecSource specs =
      options.attributes ? layers::layerSpecsOf(*options.attributes) : layers::LayerSpecSource();
  if (thinWalls)
    specs = [asked = specs, thinWalls](FaceUse use, const Vec3& x) -> std::optional<attrib::LayerStack> {
      if (asked)
        if (std::optional<attrib::LayerStack> s = asked(use, x)) return s;
      return thinWalls(use, x);
    };
  result.layerOfTet.clear();
  result.prisms = 0;
  result.layerReport.reset();
  result.layerFailure.reset();
  std::optional<layers::LayerResult> grownLayers;
  const bool withLayers = options.fillVolume && specs && layers::anyLayeredUse(model, specs);
  if (withLayers && !result.surface.capAt) {
    // Where the layers would leave the fill a slab much thinner than the triangles on
    // either side, TetGen could only fill it with flat tets: mesh the surface again finer
    // there (once; later passes keep the cap).
    auto sizes = std::make_shared<layers::FillSizes>(layers::fillSizes(
        result.mesh, model, totalsOf(specs), options.layers.proximity, options.layers.fillSizing));
    if (sizes->count() > 0) {
      char line[240];
      std::snprintf(line, sizeof line,
                    "refine: %d wall vertices' layers leave the fill a slab under 1/%g of the "
                    "mesh size: meshing the surface again, down to %.4g there",
                    sizes->count(), options.layers.fillSizing.maxSlabAspect, sizes->smallest());
      log.info(line);
      result.fillRefinedVertices = sizes->count();
      result.fillRefinedSize = sizes->smallest();
      result.surface.capAt = [sizes](const Vec3& p) { return sizes->at(p); };
      meshSurfaces(model, options, result, log);
    }
  }
  if (withLayers) {
    // Flat surface triangles are repaired now, while no layer rests on them yet: on a
    // layered face they would give folded prisms, and next to one the fill could not
    // change them any more.
    volume::repairFlatSurfaceTriangles(result.mesh, faceRegionsOf(model),
                                       volumeOptionsFor(model, options.volume), log);
    StageTimer timer(log, "layers");
    try {
      grownLayers = layers::growLayers(result.mesh, model, specs, options.layers);
    } catch (const Error& e) {
      // growLayers throws Meshing errors only before it changes the mesh (others are bugs),
      // so the surface mesh can still be filled as if there were no layers.
      if (options.strictLayers || e.kind() != ErrorKind::Meshing) throw;
      result.layerFailure = e.what();
      log.warn(model.sourceName() + ": " + e.what() + "; meshing without layers");
    }
    if (grownLayers) {
      result.layerOfTet = grownLayers->layerOfTet;
      result.prisms = grownLayers->prisms;
      result.layerReport = layers::makeLayerReport(*grownLayers, result.mesh, model);
      result.layerReport->fillRefinedVertices = result.fillRefinedVertices;
      result.layerReport->fillRefinedSize = result.fillRefinedSize;
      result.times.layers = timer.done(std::to_string(grownLayers->curves.size()) +
                                       " growth curves, " + std::to_string(grownLayers->prisms) +
                                       " prisms, " + std::to_string(grownLayers->layerTets) +
                                       " layer tets");
    }
  }
  if (grownLayers) {
    const layers::LayerResult& grown = *grownLayers;
    StageTimer volumeTimer(log, "volume");
    const int before = result.mesh.count(mesh::Topo::Vertex);
    const int layerTets = result.mesh.count(mesh::Topo::Tet);
    // Model face uses with layers already have their tets: that side is not cavity.
    const std::set<FaceUse> layered(grown.layeredUses.begin(), grown.layeredUses.end());
    std::vector<volume::CavityFace> cavity;
    // A face without layers that the layers run onto (7.6) has their tets on one side of
    // its footprint triangles.
    std::map<mesh::Entity, int> footprintSide(grown.footprint.begin(), grown.footprint.end());
    for (volume::CavityFace f : volume::modelCavityFaces(result.mesh, faceRegionsOf(model))) {
      const int tag = result.mesh.classification(f.face).tag;
      if (layered.count(FaceUse{tag, -1})) f.below = -1;
      if (layered.count(FaceUse{tag, +1})) f.above = -1;
      if (auto it = footprintSide.find(f.face); it != footprintSide.end()) {
        if (it->second >= 0) f.above = -1;
        if (it->second <= 0) f.below = -1;
      }
      if (f.below >= 0 || f.above >= 0) cavity.push_back(f);
    }
    // A triangle on a face between two regions whose columns on both sides carry no tets
    // is exposed to both: one cavity face with a region on each side (TetGen must see
    // every triangle once).
    std::map<mesh::Entity, size_t> cavityIndex;
    for (size_t i = 0; i < cavity.size(); ++i) cavityIndex.emplace(cavity[i].face, i);
    for (const layers::ExposedFace& e : grown.exposed) {
      const volume::CavityFace f = e.cavitySide > 0 ? volume::CavityFace{e.face, -1, e.region}
                                                    : volume::CavityFace{e.face, e.region, -1};
      auto [it, fresh] = cavityIndex.emplace(e.face, cavity.size());
      if (fresh) {
        cavity.push_back(f);
        continue;
      }
      volume::CavityFace& known = cavity[it->second];
      if (f.below >= 0) known.below = f.below;
      if (f.above >= 0) known.above = f.above;
    }
    volume::fillCavity(result.mesh, cavity, volumeOptionsFor(model, options.volume), log);
    result.layerOfTet.resize(result.mesh.capacity(mesh::Topo::Tet), -1);
    result.times.volume = volumeTimer.done(
        std::to_string(result.mesh.count(mesh::Topo::Tet) - layerTets) + " tets, " +
        std::to_string(result.mesh.count(mesh::Topo::Vertex) - before) + " interior vertices");
  } else if (options.fillVolume) {
    StageTimer timer(log, "volume");
    const int before = result.mesh.count(mesh::Topo::Vertex);
    volume::fillVolume(result.mesh, faceRegionsOf(model), volumeOptionsFor(model, options.volume),
                       log);
    result.times.volume = timer.done(
        std::to_string(result.mesh.count(mesh::Topo::Tet)) + " tets, " +
        std::to_string(result.mesh.count(mesh::Topo::Vertex) - before) + " interior vertices");
  }
  applyThicknessRequests(model, options, result, log);
  {
    StageTimer timer(log, "check");
    auto problems = checkAgainstModel(result.mesh, model);
    if (!problems.empty()) {
      std::string msg = model.sourceName() + ": the mesh failed its checks:";
      for (size_t i = 0; i < problems.size() && i < 10; ++i) msg += "\n  " + problems[i];
      throwMeshing(msg);
    }
    // The largest dihedral angle, in the layers and in the fill: a flat tet (near 180
    // degrees) is what solvers choke on, so say where it is.
    double worstLayer = 0, worstFill = 0;
    int flat = 0;
    for (mesh::Entity t : result.mesh.entities(3)) {
      const auto v = result.mesh.vertices(t);
      double angles[6];
      mesh::tetDihedralAngles(result.mesh.point(v[0]), result.mesh.point(v[1]),
                              result.mesh.point(v[2]), result.mesh.point(v[3]), angles);
      const double worst = *std::max_element(angles, angles + 6);
      const bool layer = t.index < int(result.layerOfTet.size()) && result.layerOfTet[t.index] >= 0;
      (layer ? worstLayer : worstFill) = std::max(layer ? worstLayer : worstFill, worst);
      if (worst >= 175.0) ++flat;
    }
    char buf[160];
    if (result.layerOfTet.empty())
      std::snprintf(buf, sizeof buf, "valid; largest dihedral %.1f deg; %d tets at 175 deg or more",
                    worstFill, flat);
    else
      std::snprintf(buf, sizeof buf,
                    "valid; largest dihedral %.1f deg in the layers, %.1f deg in the fill; %d "
                    "tets at 175 deg or more",
                    worstLayer, worstFill, flat);
    result.times.check = timer.done(buf);
  }
}

// Deficient paths left by the thickness requests' passes.
int deficientPaths(const PipelineResult& result) {
  int n = 0;
  for (const thin::ThickenReport& r : result.thickness) n += r.after.deficient;
  return n;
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
  std::map<int, std::set<int>> facesFor;  // elements -> faces, as applyThicknessRequests
  for (const attrib::ThicknessRequest& r : options.attributes->thickness()) {
    if (r.entity.dim == 2) facesFor[r.elements].insert(r.entity.tag);
    if (r.entity.dim == 3)
      for (FaceUse u : model.usesOfRegion(r.entity.tag)) facesFor[r.elements].insert(u.face);
  }
  ThinWalls all;                  // the walls of every request (the most elements where several ask)
  int walls = 0;
  for (const auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;
    const ThinWallOptions two = options.thinWalls;
    const std::vector<int> list(faces.begin(), faces.end());
    ThinWalls found = findThinWalls(result.mesh, model, list, elements, rebuilt, two);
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
      found = findThinWalls(result.mesh, model, list, elements, keep, two, thin);
    }
    for (const std::string& n : found.notes) log.info("thin walls: " + n);
    for (const auto& [u, stack] : found.stacks) {
      auto [it, fresh] = all.stacks.try_emplace(u, stack);
      if (!fresh && stack.elements > it->second.elements) it->second = stack;
      all.thickness[u] = found.thickness.at(u);
    }
    for (auto [f, h] : found.stripSizes) {
      auto [it, fresh] = all.stripSizes.try_emplace(f, h);
      if (!fresh) it->second = std::min(it->second, h);
    }
  }
  if (all.stacks.empty()) return false;
  walls = int(all.stacks.size());
  const std::vector<double> faceSize = meanEdgeLengthOnFaces(result.mesh, model);
  const layers::LayerSpecSource specs = thinWallSpecs(all, faceSize);
  log.info("thin walls: " + std::to_string(walls) + " face use(s) with deficient paths grow thin-wall layers (" +
           std::to_string(deficient) + " deficient paths): meshing again");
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
  laid.refinements = result.refinements;
  try {
    runMeshingPass(model, options, laid, log, specs);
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
  for (thin::ThickenReport& r : laid.thickness) {
    for (const thin::ThickenReport& first : result.thickness)
      if (first.through == r.through) r.before = first.before;
    // Why paths are left: the column method and the body rebuild do not run beside layers,
    // so the thickenning's own reasons say nothing here.
    for (thin::RemainingPath& p : r.remaining) {
      bool grows = false;
      for (int side : {-1, +1}) grows = grows || all.stacks.count(FaceUse{p.face, side});
      p.reason = grows ? "the thin-wall layers on its face are lowered or end at this vertex (where they meet a "
                         "face without them, collide or converge: the layer report says where, per face)"
                       : "its face grows no thin-wall layers (it had no deficient path on the first mesh)";
    }
  }
  laid.thinWallUses = walls;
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
  std::map<int, std::set<int>> facesFor;  // elements -> faces, as applyThicknessRequests
  for (const attrib::ThicknessRequest& r : options.attributes->thickness()) {
    if (r.entity.dim == 2) facesFor[r.elements].insert(r.entity.tag);
    if (r.entity.dim == 3)
      for (FaceUse u : model.usesOfRegion(r.entity.tag)) facesFor[r.elements].insert(u.face);
  }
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
    const thin::PathSplitStats splits =
        near.empty() ? thin::PathSplitStats{} : thin::splitDeficientPaths(cut.mesh, model, so, po);
    r.outlineSplits = splits.splits;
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

void applyAttributeSizes(const std::shared_ptr<const attrib::AttributeSet>& attributes,
                         const model::Model& model, surface::SurfaceOptions& surface) {
  if (!attributes) return;
  const attrib::AttributeSet& set = *attributes;
  if (!(surface.size > 0) && set.globalSize()) surface.size = *set.globalSize();
  bool varyingFaces = false, varyingEdges = false;
  for (int f = 0; f < model.count(2); ++f) {
    if (surface.faceSizes.count(f)) continue;
    if (!set.faceSizeIsConstant(f)) {
      varyingFaces = true;
      continue;
    }
    double h = set.faceSizeAt(f, model.centroid(EntityId{2, f}));
    if (h > 0) surface.faceSizes[f] = h;
  }
  for (int e = 0; e < model.count(1); ++e) {
    if (surface.edgeSizes.count(e) || !set.edgeSizes()[e]) continue;
    if (set.edgeSizes()[e]->size.isConstant()) surface.edgeSizes[e] = set.edgeSizeAt(e, Vec3::Zero());
    else varyingEdges = true;
  }
  // Expressions share one evaluator each: serialise in case Gmsh asks from several threads.
  auto lock = std::make_shared<std::mutex>();
  if (varyingFaces)
    surface.faceSizeAt = [attributes, lock](int face, const Vec3& p) {
      std::lock_guard<std::mutex> guard(*lock);
      return attributes->faceSizeAt(face, p);
    };
  if (varyingEdges)
    surface.edgeSizeAt = [attributes, lock](int edge, const Vec3& p) {
      std::lock_guard<std::mutex> guard(*lock);
      return attributes->edgeSizeAt(edge, p);
    };
}

PipelineResult runPipeline(const model::Model& model, const PipelineOptions& options,
                           const Logger& log) {
  PipelineResult result;
  result.surface = options.surface;
  if (options.attributes) {
    const attrib::AttributeSet& set = *options.attributes;
    applyAttributeSizes(options.attributes, model, result.surface);
    int faceSizes = 0, edgeSizes = 0;
    for (int f = 0; f < model.count(2); ++f)
      faceSizes += set.faceSizeAt(f, model.centroid(EntityId{2, f})) > 0;
    for (int e = 0; e < model.count(1); ++e) edgeSizes += set.edgeSizes()[e].has_value();
    log.info("attrib: " + std::to_string(set.layers().size()) + " face uses with layers, " +
             std::to_string(faceSizes) + " faces and " + std::to_string(edgeSizes) +
             " edges with sizes, " + std::to_string(set.thickness().size()) +
             " thickness requests" +
             (set.globalSize() ? ", global size " + attrib::formatNumber(*set.globalSize()) : ""));
  }
  for (;;) {
    runMeshingPass(model, options, result, log);
    if (!options.fillVolume || options.volumeTolerance <= 0) break;
    // Volume accuracy: regions whose tets miss the CAD volume by more than the tolerance
    // have their faces meshed again, finer (chords on curved faces cut volume off).
    std::vector<double> dev = volumeDeviations(result.mesh, model);
    std::vector<int> bad;
    for (int r = 0; r < model.count(3); ++r)
      if (std::abs(dev[r]) > options.volumeTolerance) bad.push_back(r);
    if (bad.empty()) break;
    if (result.refinements == options.maxRefinements) {
      for (int r : bad)
        log.warn(model.sourceName() + ": region " + std::to_string(r) + " volume is off by " +
                 percent(dev[r]) + " from the CAD volume after " +
                 std::to_string(result.refinements) + " refinements");
      break;
    }
    std::vector<double> h = meanEdgeLengthOnFaces(result.mesh, model);
    std::set<int> faces;
    for (int r : bad)
      for (const FaceUse& u : model.usesOfRegion(r)) faces.insert(u.face);
    for (int f : faces)
      if (h[f] > 0) result.surface.faceSizes[f] = 0.5 * h[f];
    ++result.refinements;
    log.info("refine: " + std::to_string(bad.size()) + " region(s) off the CAD volume by more than " +
             percent(options.volumeTolerance) + " (worst " +
             percent(*std::max_element(dev.begin(), dev.end(), [](double a, double b) {
               return std::abs(a) < std::abs(b);
             })) +
             "): meshing their " + std::to_string(faces.size()) + " faces again at half size");
  }
  // Thin walls inside thick regions: grown as layers, or cut out along model edges where
  // that closes them off; whichever leaves fewer deficient paths.
  if (options.attributes && !options.attributes->thickness().empty() && deficientPaths(result) > 0) {
    PipelineResult isotropic = result;
    layThinWalls(model, options, result, log);
    if (deficientPaths(result) > 0) {
      cutThinWalls(model, options, isotropic, log);
      if (isotropic.thinCuts > 0 && deficientPaths(isotropic) < deficientPaths(result)) {
        log.info("thin walls: the cut leaves fewer deficient paths than the thin-wall layers: keeping the cut");
        result = std::move(isotropic);
      }
    }
  }
  return result;
}

}  // namespace galm::driver
