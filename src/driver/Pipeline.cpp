#include "common/Thresholds.h"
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
#include "common/Parallel.h"
#include "common/Predicates.h"
#include "driver/SurfaceCheck.h"
#include "driver/MeshingPass.h"
#include "driver/ThinPasses.h"
#include "layers/LayerGrowth.h"
#include "mesh/Quality.h"
#include "mesh/Verify.h"
#include "surface/MshFile.h"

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
  const std::map<int, std::set<int>> facesFor = thicknessFaces(*options.attributes, model);
  for (auto& [elements, faces] : facesFor) {
    if (elements < 2) continue;  // one element through needs nothing
    StageTimer timer(log, "thickness");
    thin::ThickenOptions o;
    o.through = elements;
    o.scaleInvariant = options.volume.scaleInvariant;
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
  // Faces in parallel chunks, each with its own problems, joined in chunk order.
  const std::vector<mesh::Entity> faces = m.entities(2);
  constexpr size_t kChunk = 16384;
  struct FaceChunk {
    std::vector<std::string> problems;
    std::vector<int> trianglesOnFace;
  };
  std::vector<FaceChunk> chunks((faces.size() + kChunk - 1) / kChunk);
  parallelChunks(faces.size(), kChunk, [&](size_t begin, size_t end) {
    FaceChunk& c = chunks[begin / kChunk];
    c.trianglesOnFace.assign(size_t(model.count(2)), 0);
    for (size_t i = begin; i < end && c.problems.size() < 50; ++i) {
      const mesh::Entity t = faces[i];
      const EntityId on = m.classification(t);
      const auto up = m.up(t);
      if (on.dim != 2) {
        if (volumeMesh && up.size() != 2) c.problems.push_back("an interior face has " + std::to_string(up.size()) + " tets");
        continue;
      }
      ++c.trianglesOnFace[size_t(on.tag)];
      if (!volumeMesh) continue;
      // The regions on its two sides, as sorted lists of at most two.
      std::array<int, 2> want{-1, -1}, got{-1, -1};
      int nWant = 0, nGot = 0;
      for (int s = 0; s < 2; ++s)
        if (regions[on.tag][s] >= 0) want[nWant++] = regions[on.tag][s];
      for (mesh::Entity r : up)
        if (nGot < 2) got[nGot++] = m.classification(r).tag;
      if (want[0] > want[1] && nWant == 2) std::swap(want[0], want[1]);
      if (got[0] > got[1] && nGot == 2) std::swap(got[0], got[1]);
      if (size_t(nWant) != up.size() || want != got)
        c.problems.push_back("a triangle on model face " + std::to_string(on.tag) + " has " +
                             std::to_string(up.size()) + " tets in the wrong regions (expected " +
                             std::to_string(nWant) + ")");
    }
  });
  for (FaceChunk& c : chunks) {
    for (std::string& p : c.problems) add(std::move(p));
    for (size_t f = 0; f < c.trianglesOnFace.size(); ++f) trianglesOnFace[f] += c.trianglesOnFace[f];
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
// repair and the fold repair can split a model edge or face and put the new vertex on the
// CAD geometry.
volume::VolumeOptions volumeOptionsFor(const model::Model& model, volume::VolumeOptions o) {
  const volume::ClosestPointFn closest = [&model](EntityId on, const Vec3& x, Vec3& point,
                                                  Vec2& param) {
    const model::ClosestPoint c =
        on.dim == 1 ? model.closestPointOnEdge(on.tag, x) : model.closestPointOnFace(on.tag, x);
    point = c.point;
    param = c.param;
    return true;
  };
  if (!o.flatTriangles.closestPoint) o.flatTriangles.closestPoint = closest;
  if (!o.vertices.closestPoint) o.vertices.closestPoint = closest;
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
    } catch (const Error& e) {  // a formula not valid here (the laws' input error)
      if (e.kind() != ErrorKind::Input) throw;
    }
    return std::nullopt;
  };
}

}  // namespace

void runMeshingPass(const model::Model& model, const PipelineOptions& options,
                    PipelineResult& result, const Logger& log,
                    const layers::LayerSpecSource& thinWalls) {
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
  result.layerPrisms.clear();
  result.layerCells = 0;
  result.prisms = 0;
  result.layerReport.reset();
  result.layerFailure.reset();
  std::optional<layers::LayerResult> grownLayers;
  const bool withLayers = options.fillVolume && specs && layers::anyLayeredUse(model, specs);
  if (withLayers && !result.fillSized) {
    result.fillSized = true;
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
      // On top of a cap already there (the side strips of thin walls).
      result.surface.capAt = [sizes, before = result.surface.capAt](const Vec3& p) {
        const double cap = before ? before(p) : -1.0;
        const double fill = sizes->at(p);
        return cap > 0 && cap < fill ? cap : fill;
      };
      meshSurfaces(model, options, result, log);
    }
  }
  if (withLayers) {
    // Flat surface triangles are repaired now, while no layer rests on them yet: on a
    // layered face they would give folded prisms, and next to one the fill could not
    // change them any more.
    volume::repairFlatSurfaceTriangles(result.mesh, faceRegionsOf(model),
                                       volumeOptionsFor(model, options.volume), log);
    if (!options.dumpSurface.empty()) surface::writeMsh(result.mesh, {}, options.dumpSurface);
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
      result.layerPrisms = grownLayers->prismCells;
      result.layerCells = grownLayers->layerCells;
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
  checkStage(model, result, log);
}

void checkStage(const model::Model& model, PipelineResult& result, const Logger& log) {
  StageTimer timer(log, "check");
  auto problems = checkAgainstModel(result.mesh, model);
  if (!problems.empty()) {
    std::string msg = model.sourceName() + ": the mesh failed its checks:";
    for (size_t i = 0; i < problems.size() && i < 10; ++i) msg += "\n  " + problems[i];
    throwMeshing(msg);
  }
  // The largest dihedral angle, in the layers and in the fill: a flat tet (near 180
  // degrees) is what solvers choke on, so say where it is.
  // Tallied per chunk of cells and joined (maxima and counts: the same whatever the order).
  struct Tally {
    double worstLayer = 0, worstFill = 0;
    int flat = 0, over170Layer = 0, over170Fill = 0;
  };
  const std::vector<mesh::Entity> cells = result.mesh.entities(3);
  constexpr size_t kChunk = 16384;
  std::vector<Tally> tallies((cells.size() + kChunk - 1) / kChunk);
  parallelChunks(cells.size(), kChunk, [&](size_t begin, size_t end) {
    Tally& t = tallies[begin / kChunk];
    for (size_t i = begin; i < end; ++i) {
      const mesh::Entity c = cells[i];
      if (c.topo != mesh::Topo::Tet) continue;
      const auto v = result.mesh.vertices(c);
      double angles[6];
      mesh::tetDihedralAngles(result.mesh.point(v[0]), result.mesh.point(v[1]), result.mesh.point(v[2]),
                              result.mesh.point(v[3]), angles);
      const double worst = *std::max_element(angles, angles + 6);
      const bool layer = c.index < int(result.layerOfTet.size()) && result.layerOfTet[c.index] >= 0;
      double& into = layer ? t.worstLayer : t.worstFill;
      into = std::max(into, worst);
      if (worst >= kFlatDihedralDeg) ++t.flat;
      if (worst > kFillMaxDihedralDeg) ++(layer ? t.over170Layer : t.over170Fill);
    }
  });
  double worstLayer = 0, worstFill = 0;
  int flat = 0, over170Layer = 0, over170Fill = 0;
  for (const Tally& t : tallies) {
    worstLayer = std::max(worstLayer, t.worstLayer), worstFill = std::max(worstFill, t.worstFill);
    flat += t.flat, over170Layer += t.over170Layer, over170Fill += t.over170Fill;
  }
  char buf[200];
  if (result.layerOfTet.empty())
    std::snprintf(buf, sizeof buf, "valid; largest dihedral %.1f deg; %d tets over %g deg, %d at %g deg or more",
                  worstFill, over170Fill, kFillMaxDihedralDeg, flat, kFlatDihedralDeg);
  else
    std::snprintf(buf, sizeof buf,
                  "valid; largest dihedral %.1f deg in the layers, %.1f deg in the fill; tets over %g deg: "
                  "%d in the layers, %d in the fill; %d at %g deg or more",
                  worstLayer, worstFill, kFillMaxDihedralDeg, over170Layer, over170Fill, flat, kFlatDihedralDeg);
  result.times.check = timer.done(buf);
}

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
  meshThinWalls(model, options, result, log);
  if (options.hybrid) makeHybrid(model, result, log);
  return result;
}

void makeHybrid(const model::Model& model, PipelineResult& result, const Logger& log) {
  StageTimer timer(log, "hybrid");
  result.layerOfPrism.clear();
  result.hybrid = layers::hybridize(result.mesh, result.layerPrisms, result.layerOfPrism, result.layerOfTet);
  const std::vector<std::string> problems = checkAgainstModel(result.mesh, model);
  if (!problems.empty())
    throwMeshing(model.sourceName() + ": the hybrid mesh failed its checks: " + problems.front());
  const layers::HybridStats& h = *result.hybrid;
  char share[96];
  std::snprintf(share, sizeof share, "%.2f%%; %.2f%% of all the ",
                100.0 * h.prisms / double(std::max<size_t>(1, result.layerPrisms.size())),
                100.0 * h.prisms / std::max(1, result.layerCells));
  timer.done(std::to_string(h.prisms) + " prisms of " + std::to_string(result.layerPrisms.size()) +
             " layer prisms (" + share + std::to_string(result.layerCells) +
             " layer cells, with the transition and blend base cells), " + std::to_string(h.pyramids) + " pyramids (" + std::to_string(h.shellPyramids) + " with a new apex), " + std::to_string(h.tets) +
             " tets; " + std::to_string(h.splitPrisms) + " layer prisms stay tets (" +
             std::to_string(h.invalidPrisms) + " with a non-positive decomposition, " +
             std::to_string(h.unmatchedPrisms) + " with a side quad facing neither a quad nor a pyramid's base, " +
             std::to_string(h.changedPrisms) + " changed after the layer stage)");
}

}  // namespace galm::driver
