#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "apps/Commands.h"
#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Log.h"
#include "common/Parallel.h"
#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "io/HtmlReport.h"
#include "io/MeshSlice.h"
#include "io/QualityReport.h"
#include "mesh/Quality.h"
#include "io/CgnsWriter.h"
#include "io/FoamWriter.h"
#include "io/Su2Writer.h"
#include "io/VtuWriter.h"
#include "layers/LayerReport.h"
#include "surface/MshFile.h"
#include "thin/Thicken.h"

#include <nlohmann/json.hpp>

namespace galm::apps {

namespace {
std::string& currentInputSlot() {
  static std::string input;
  return input;
}
void setCurrentInput(const std::string& input) { currentInputSlot() = input; }
}  // namespace

std::string currentInput() { return currentInputSlot(); }

namespace {

struct MeshArgs {
  std::string input;
  std::string output;
  std::string format;
  std::string report;
  std::string reportHtml;
  std::string attributes;
  bool strictLayers = false;   // accepted for old scripts: strict is the default
  bool allowNoLayers = false;
  // The defaults are the option structs' own (one source of truth).
  double size = 0.0;
  int elementsPerCircle = driver::PipelineOptions{}.surface.elementsPerCircle;
  double minSize = 0.0;
  double quality = driver::PipelineOptions{}.volume.maxRadiusEdgeRatio;
  double minDihedral = driver::PipelineOptions{}.volume.minDihedralDeg;
  double maxVolume = 0.0;
  double volumeTolerance = driver::PipelineOptions{}.volumeTolerance;
  double gapFraction = driver::PipelineOptions{}.layers.proximity.gapFraction;
  double layerClearance = driver::PipelineOptions{}.layers.clearance;
  double fillSlabAspect = layers::FillSizingOptions{}.maxSlabAspect;
  std::string elements = "tets";
  bool ascii = false;
  bool scaleInvariant = driver::PipelineOptions{}.volume.scaleInvariant;
  int threads = 0;  // 0: every core
  std::string dumpSurface;
  std::string dumpTetgen;
  bool quiet = false;
};

std::string formatOf(const MeshArgs& a) {
  std::string ext = std::filesystem::path(a.output).extension().string();
  for (auto& c : ext) c = char(std::tolower(c));
  std::string fromExt = ext == ".msh" ? "msh" : ext == ".vtu" ? "vtu" : ext == ".su2" ? "su2" : ext == ".cgns" ? "cgns" : "";
  if (!a.format.empty()) {
    if (!fromExt.empty() && fromExt != a.format)
      throw Error(ErrorKind::Usage, "--format " + a.format + " contradicts the output name '" +
                                        a.output + "'");
    return a.format;
  }
  if (fromExt.empty())
    throw Error(ErrorKind::Usage, "cannot tell the format of '" + a.output +
                                      "': name it .msh, .vtu or .su2, or give --format (foam: OUT is a case folder)");
  return fromExt;
}

// The thin-section reports under "thickness" in the quality report's JSON.
std::string addThicknessToJson(const std::string& json,
                               const std::vector<thin::ThickenReport>& reports) {
  if (reports.empty()) return json;
  nlohmann::json j = nlohmann::json::parse(json);
  j["thickness"] = nlohmann::json::array();
  for (const thin::ThickenReport& r : reports) j["thickness"].push_back(nlohmann::json::parse(thin::toJson(r)));
  return j.dump(2);
}

// The boundary kind of each model face: the attribute file's `bc:`, else a wall where the
// face grows layers, else none.
std::map<int, io::BoundaryKind> boundaryKinds(const model::Model& model, const attrib::AttributeSet* attributes) {
  std::map<int, io::BoundaryKind> kinds;
  if (!attributes) return kinds;
  for (int f = 0; f < model.count(2); ++f) {
    if (const std::optional<attrib::BoundaryType> bc = attributes->boundaryTypeOf(f)) {
      switch (*bc) {
        case attrib::BoundaryType::Wall: kinds[f] = io::BoundaryKind::Wall; break;
        case attrib::BoundaryType::Symmetry: kinds[f] = io::BoundaryKind::Symmetry; break;
        case attrib::BoundaryType::Inflow: kinds[f] = io::BoundaryKind::Inflow; break;
        case attrib::BoundaryType::Outflow: kinds[f] = io::BoundaryKind::Outflow; break;
        case attrib::BoundaryType::Farfield: kinds[f] = io::BoundaryKind::Farfield; break;
      }
      continue;
    }
    for (int side : {-1, +1})
      if (attributes->layersOf(FaceUse{f, side})) kinds[f] = io::BoundaryKind::Wall;
  }
  return kinds;
}

// The hybrid merge's counts under "hybrid" in the quality report's JSON.
std::string addHybridToJson(const std::string& json, const driver::PipelineResult& result) {
  if (!result.hybrid) return json;
  const layers::HybridStats& h = *result.hybrid;
  nlohmann::json j = nlohmann::json::parse(json);
  const double cells = double(result.layerCells);
  j["hybrid"] = {{"layerCells", result.layerCells},
                 {"layerPrisms", result.layerPrisms.size()},
                 {"prisms", h.prisms},
                 {"prismShareOfLayerPrisms", result.layerPrisms.empty() ? 1.0 : h.prisms / double(result.layerPrisms.size())},
                 {"prismShareOfLayerCells", cells > 0 ? h.prisms / cells : 1.0},
                 {"pyramids", h.pyramids},
                 {"centroidSplits", h.centroidSplits},
                 {"boundaryQuads", h.boundaryQuads},
                 {"shellPyramids", h.shellPyramids},
                 {"splitPrisms", h.splitPrisms},
                 {"invalidPrisms", h.invalidPrisms},
                 {"unmatchedPrisms", h.unmatchedPrisms},
                 {"changedPrisms", h.changedPrisms},
                 {"tets", h.tets}};
  return j.dump(2);
}

// The report page's slices: at the thinnest layers (the layer report's worst place) and at
// the tet with the largest dihedral angle, each across the nearest wall.
std::vector<std::string> reportSlices(const driver::PipelineResult& result) {
  std::vector<std::string> out;
  const mesh::Mesh& m = result.mesh;
  if (result.layerReport && !result.layerReport->worst.empty()) {
    const layers::ThinnedPlace& w = result.layerReport->worst.front();
    char title[160];
    std::snprintf(title, sizeof title, "the thinnest layers: %d of %d layers, total %.4g of %.4g", w.count, w.requestedCount,
                  w.total, w.targetTotal);
    out.push_back(io::sliceSvg(m, result.layerOfTet, result.layerOfPrism, io::sliceAcrossWall(m, w.point, 12, title)));
  }
  double worst = -1;
  Vec3 at = Vec3::Zero();
  for (mesh::Entity t : m.entities(3)) {
    if (t.topo != mesh::Topo::Tet) continue;
    const mesh::EntityList v = m.vertices(t);
    const double d = mesh::tetMaxDihedralAngle(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
    if (d > worst) worst = d, at = 0.25 * (m.point(v[0]) + m.point(v[1]) + m.point(v[2]) + m.point(v[3]));
  }
  if (worst >= 0) {
    char title[96];
    std::snprintf(title, sizeof title, "the worst tet: largest dihedral angle %.2f degrees", worst);
    out.push_back(io::sliceSvg(m, result.layerOfTet, result.layerOfPrism, io::sliceAcrossWall(m, at, 8, title)));
  }
  return out;
}

int runMesh(const MeshArgs& a) {
  const std::string format = formatOf(a);
  std::error_code ec;
  if (std::filesystem::path(a.output).has_parent_path() &&
      !std::filesystem::is_directory(std::filesystem::path(a.output).parent_path(), ec))
    throwInput(a.output + ": output folder does not exist");

  setThreadCount(a.threads);
  Logger log(a.quiet ? nullptr : &std::cerr);
  StageTimer total(log, "total");
  StageTimer modelTimer(log, "model");
  model::Model model = model::Model::load(a.input);
  for (const std::string& w : model.warnings()) log.warn(w);
  modelTimer.done(std::to_string(model.count(3)) + " regions, " + std::to_string(model.count(2)) +
                  " faces, " + std::to_string(model.count(1)) + " edges, " +
                  std::to_string(model.count(0)) + " vertices");

  driver::PipelineOptions options;
  if (!a.attributes.empty()) {
    // Read and validate before any meshing: a mistake in the file costs no meshing time.
    auto set = std::make_shared<attrib::AttributeSet>(attrib::loadAttributes(a.attributes, model));
    for (const std::string& w : set->warnings()) log.info("warning: " + w);
    options.attributes = set;
  }
  options.strictLayers = !a.allowNoLayers;
  options.surface.size = a.size;
  options.surface.scaleInvariant = options.volume.scaleInvariant = a.scaleInvariant;
  options.surface.elementsPerCircle = a.elementsPerCircle;
  options.surface.minSize = a.minSize;
  options.volume.maxRadiusEdgeRatio = a.quality;
  options.volume.minDihedralDeg = a.minDihedral;
  options.volume.maxVolume = a.maxVolume;
  options.volumeTolerance = a.volumeTolerance;
  options.layers.proximity.gapFraction = a.gapFraction;
  options.layers.clearance = a.layerClearance;
  options.layers.fillSizing.maxSlabAspect = a.fillSlabAspect;
  options.hybrid = a.elements == "hybrid";
  options.dumpSurface = a.dumpSurface;
  options.volume.dumpInput = a.dumpTetgen;
  driver::PipelineResult result = driver::runPipeline(model, options, log);

  StageTimer writeTimer(log, "write");
  if (format == "msh") {
    surface::PhysicalNames names;
    for (int f = 0; f < model.count(2); ++f) names.faces.push_back(model.name(EntityId{2, f}));
    for (int r = 0; r < model.count(3); ++r) names.regions.push_back(model.name(EntityId{3, r}));
    // The model's absolute path goes into the file, for galm thicken to find it.
    surface::writeMsh(result.mesh, names, a.output, result.layerOfTet,
                      std::filesystem::absolute(a.input).lexically_normal().string(), result.layerOfPrism,
                      a.ascii ? surface::MshEncoding::Ascii : surface::MshEncoding::Binary);
  } else if (format == "foam" || format == "cgns") {
    std::vector<std::string> faceNames, regionNames;
    for (int f = 0; f < model.count(2); ++f) faceNames.push_back(model.name(EntityId{2, f}));
    for (int r = 0; r < model.count(3); ++r) regionNames.push_back(model.name(EntityId{3, r}));
    const std::map<int, io::BoundaryKind> kinds = boundaryKinds(model, options.attributes.get());
    if (format == "foam") io::writeFoam(result.mesh, io::FoamPatches{faceNames, regionNames, kinds}, a.output);
    else io::writeCgns(result.mesh, io::CgnsNames{faceNames, regionNames, kinds}, a.output);
  } else if (format == "su2") {
    std::vector<std::string> names;
    for (int f = 0; f < model.count(2); ++f) names.push_back(model.name(EntityId{2, f}));
    io::writeSu2(result.mesh, names, a.output);
  } else {
    io::writeVtu(result.mesh, a.output, result.layerOfTet, result.layerOfPrism,
                 a.ascii ? io::VtuEncoding::Ascii : io::VtuEncoding::Binary);
  }
  if (!a.report.empty() || !a.reportHtml.empty()) {
    io::QualityReport report = io::computeQualityReport(result.mesh);
    for (int r = 0; r < model.count(3); ++r) report.regionCadVolume[r] = model.measure(EntityId{3, r});
    std::string json = io::toJson(report);
    if (result.layerReport) json = layers::addLayersToJson(json, *result.layerReport);
    if (result.layerFailure) json = layers::addLayerFailureToJson(json, *result.layerFailure);
    json = addThicknessToJson(json, result.thickness);
    json = addHybridToJson(json, result);
    if (!a.report.empty()) writeTextAtomically(a.report, json);
    if (!a.reportHtml.empty())
      writeTextAtomically(a.reportHtml, io::htmlReport(std::filesystem::path(a.input).filename().string(), json,
                                                       reportSlices(result)));
  }
  writeTimer.done(a.output + (a.report.empty() ? "" : ", " + a.report) + (a.reportHtml.empty() ? "" : ", " + a.reportHtml));
  total.done(std::to_string(result.mesh.count(mesh::Topo::Tet)) + " tets" +
             (result.hybrid ? ", " + std::to_string(result.hybrid->prisms) + " prisms, " +
                                  std::to_string(result.hybrid->pyramids) + " pyramids"
                            : std::string()));
  // The layer summary is the run's result (stdout), not progress (stderr): -q silences both.
  if (result.layerReport && !a.quiet) std::cout << layers::toText(*result.layerReport) << std::flush;
  if (!a.quiet)
    for (const thin::ThickenReport& r : result.thickness)
      std::cout << "thickness (" << r.through << " through):\n" << thin::toText(r) << std::flush;
  return 0;
}

}  // namespace

Command addMeshCommand(CLI::App& app) {
  auto args = std::make_shared<MeshArgs>();
  CLI::App* sub = app.add_subcommand("mesh", "Mesh a STEP, IGES or BREP model into tetrahedra");
  sub->add_option("input", args->input, "Model file (.step/.stp, .iges/.igs, .brep)")->required();
  sub->add_option("-o,--output", args->output, "Output mesh (.msh: Gmsh MSH 4.1, .vtu: VTK, .su2: SU2 native, .cgns: CGNS; with --format foam: an OpenFOAM case folder)")
      ->required();
  sub->add_option("--size", args->size, "Target edge length (default: bounding-box diagonal / 40)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--format", args->format, "Output format (default: from the output name)")
      ->check(CLI::IsMember({"msh", "vtu", "su2", "cgns", "foam"}));
  sub->add_option("--report", args->report, "Also write the quality report (JSON) here");
  sub->add_option("--report-html", args->reportHtml,
                  "Also write the report as one self-contained HTML page here: the layers per face, the "
                  "dihedral histogram, slices through the mesh at the thinnest layers and the worst tet");
  sub->add_option("--attrib", args->attributes,
                  "Attribute file (YAML): sizes, layer specifications, thickness requests "
                  "(docs/attributes.md); --size overrides its global size");
  sub->add_option("--min-size", args->minSize,
                  "Smallest edge length curvature sizing may ask for (default: size / 20)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--elements-per-circle", args->elementsPerCircle,
                  "Curvature sizing: edges per full turn of a curved face (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--quality", args->quality,
                  "TetGen radius-edge bound for interior tets (0: no quality refinement)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--min-dihedral", args->minDihedral,
                  "TetGen dihedral-angle bound (degrees) for interior tets, with --quality")
      ->check(CLI::Range(0.0, 30.0))
      ->capture_default_str();
  sub->add_option("--max-volume", args->maxVolume, "Largest interior tet volume (default: none)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--volume-tolerance", args->volumeTolerance,
                  "Remesh the faces of regions whose tet volume misses the CAD volume by more "
                  "than this fraction (0: off)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--gap-fraction", args->gapFraction,
                  "Largest share of the gap to the opposite wall one wall's layers may take "
                  "(thinned from the top to fit)")
      ->check(CLI::Range(0.01, 0.5))
      ->capture_default_str();
  sub->add_option("--layer-clearance", args->layerClearance,
                  "Distance layer tops keep from faces across the cavity, as a share of their "
                  "longest edge (0: only intersections count)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  sub->add_option("--fill-slab-aspect", args->fillSlabAspect,
                  "Where the layers would leave the volume fill a slab thinner than the surface "
                  "mesh size divided by this, mesh the surface there again finer (0: off; a "
                  "thinner slab can only be filled with flat tets)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  sub->add_flag("--strict-layers", args->strictLayers,
                "Stop (exit 4) where the attribute file's layers cannot be grown (the default)");
  sub->add_flag("--allow-no-layers", args->allowNoLayers,
                "Where the layers cannot be grown, warn and mesh without them (the report's "
                "layers section says failed, with the reason) instead of stopping with exit 4")
      ->excludes("--strict-layers");
  sub->add_option("--elements", args->elements,
                  "Cells of the boundary layers: tets (each layer prism as 3 tets, the default) or hybrid "
                  "(prisms, with pyramids where a prism's side quad faces tets)")
      ->check(CLI::IsMember({"tets", "hybrid"}))
      ->capture_default_str();
  sub->add_flag("--ascii", args->ascii, "Write MSH and VTU files as text (default: binary MSH 4.1 and appended raw VTU, smaller and faster)");
  sub->add_flag("--scale-invariant,!--no-scale-invariant", args->scaleInvariant,
                "Give Gmsh and TetGen the model scaled to a canonical size and rounded there, so that "
                "the mesh is the same up to the scale whatever unit the part is drawn in (see the "
                "README's Units); --no-scale-invariant meshes at the model's own scale")
      ->capture_default_str();
  sub->add_option("--threads", args->threads,
                  "Threads for the parallel parts of the run (0: every core); the mesh is the same "
                  "whatever the count")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--dump-surface", args->dumpSurface,
                  "Diagnostics: also write the surface mesh the layers grow from here (MSH)")
      ->group("Diagnostics");
  sub->add_option("--dump-tetgen", args->dumpTetgen,
                  "Diagnostics: also write the volume fill's TetGen input as BASE.node and BASE.poly "
                  "(the progress line gives the switches)")
      ->group("Diagnostics");
  sub->add_flag("-q,--quiet", args->quiet, "No progress lines");
  return [args] {
    setCurrentInput(args->input);
    // Every error names the model it came from: a stage's message ("volume: TetGen ...")
    // alone does not say which of a batch's files failed.
    try {
      return runMesh(*args);
    } catch (const Error& e) {
      const std::string what = e.what();
      if (e.kind() == ErrorKind::Usage || what.find(args->input) != std::string::npos) throw;
      throw Error(e.kind(), args->input + ": " + what);
    }
  };
}

}  // namespace galm::apps
