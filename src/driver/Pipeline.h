#pragma once
/// \file Pipeline.h
/// The `galm mesh` pipeline as a library call (ARCHITECTURE.md, data flow): model ->
/// surface mesh (Gmsh) -> boundary layers (where the attributes ask for them) -> volume
/// fill of the cavity left (TetGen) -> checks against the model. Every stage
/// reads the previous stage's mesh and the model; none reaches back.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attrib/AttributeSet.h"
#include "driver/ThinWallLayers.h"
#include "common/Log.h"
#include "layers/HybridCells.h"
#include "layers/LayerGrowth.h"
#include "layers/LayerReport.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "surface/SurfaceMesher.h"
#include "thin/Thicken.h"
#include "volume/VolumeMesher.h"

namespace galm::driver {

/// Options of the whole pipeline.
struct PipelineOptions {
  surface::SurfaceOptions surface;  ///< surface mesh sizes
  volume::VolumeOptions volume;     ///< TetGen quality and size
  bool fillVolume = true;           ///< false: stop after the surface mesh
  /// Largest relative difference allowed between a region's tet volume and its CAD volume;
  /// where it is exceeded, the faces of that region are meshed again with half their edge
  /// length (up to maxRefinements times), then a warning is given. 0: no such check.
  double volumeTolerance = 0.01;
  int maxRefinements = 4;           ///< passes of the volume-accuracy refinement
  /// The attribute file resolved against the model (null: none). Its sizes are applied to
  /// the surface options by applyAttributeSizes (surface.size wins over the file's global
  /// size when set); its layer specifications wait here for the layer stage.
  std::shared_ptr<const attrib::AttributeSet> attributes;
  /// What to do when the layer stage cannot grow the requested layers. true (the
  /// default): throw the layer stage's Error(Meshing), which names the face and the
  /// cause; false (`--allow-no-layers`): warn, mesh without layers (the layer stage leaves
  /// the surface mesh untouched when it fails) and record the failure in
  /// PipelineResult::layerFailure, so that the report says so.
  bool strictLayers = true;
  /// Options of the layer stage (proximity rule, clearance, repair, blends).
  layers::LayerOptions layers;
  /// Thin walls inside thick regions, grown as layers (ThinWallLayers.h).
  ThinWallOptions thinWalls;
  /// `--elements hybrid`: the layer prisms become prism cells, with pyramids where their
  /// side quads face tets (layers/HybridCells.h); false: all tets.
  bool hybrid = false;
  /// Non-empty: the surface mesh the layers grow from (after its flat triangles are
  /// repaired) is also written here as MSH, for benchmarks against other layer meshers.
  std::string dumpSurface;
};

/// Per-stage wall times in seconds (for progress lines and benchmarks).
struct StageTimes {
  double surface = 0;  ///< Gmsh surface mesh
  double layers = 0;   ///< boundary layers (0 without layer specifications)
  double volume = 0;   ///< TetGen fill
  double check = 0;    ///< verify() and the model checks
};

/// The mesh and what was measured making it.
struct PipelineResult {
  mesh::Mesh mesh;   ///< the classified mesh
  StageTimes times;  ///< seconds per stage
  int refinements = 0;  ///< volume-accuracy passes that were needed
  /// Model edges along which thin walls were cut out of thick regions (ThinCut.h); 0: none.
  int thinCuts = 0;
  /// Face uses grown as thin walls (ThinWallLayers.h); 0: none.
  int thinWallUses = 0;
  /// Model faces meshed finer where thin walls end on them (ThinWalls::endSections); 0: none.
  int thinWallEndFaces = 0;
  /// Wall vertices around which the surface was meshed finer for the fill beside the
  /// layers (layers/FillSizing.h), and the smallest size asked (0: none).
  int fillRefinedVertices = 0;
  /// The fill's refinement beside the layers was looked for (once: later passes keep it).
  bool fillSized = false;
  double fillRefinedSize = 0;
  surface::SurfaceOptions surface;  ///< the surface options of the final pass
  /// Boundary layer index (0 at the wall) of each tet, by tet index; -1 for the tets of the
  /// volume fill. Empty without layers.
  std::vector<int> layerOfTet;
  int prisms = 0;  ///< boundary layer prisms of the final pass (3 tets each)
  /// The boundary layer report of the final pass (LayerReport.h); empty without layers.
  std::optional<layers::LayerReport> layerReport;
  /// Why the layer stage failed, where it did and strictLayers was off (the mesh then has
  /// no layers); empty otherwise.
  std::optional<std::string> layerFailure;
  /// One report per thin-section pass asked for by the attribute file's `thickness:`.
  std::vector<thin::ThickenReport> thickness;
  /// The layer prisms of the final pass by their vertices, with their layer index (the
  /// hybrid merge's input).
  std::vector<std::pair<layers::LayerPrism, int>> layerPrisms;
  int layerCells = 0;  ///< cells of the final pass's layers (prisms, blend and transition cells)
  /// What the hybrid merge made (PipelineOptions::hybrid); empty without it.
  std::optional<layers::HybridStats> hybrid;
  /// Boundary layer index of each prism cell, by prism index (hybrid meshes).
  std::vector<int> layerOfPrism;
};

/// The hybrid merge (`--elements hybrid`, layers/HybridCells.h) of the layer prisms of
/// `result`, checked against the model again (throws Error(Meshing) if it fails) and logged.
void makeHybrid(const model::Model& model, PipelineResult& result, const Logger& log);

/// Relative difference (tet volume - CAD volume) / CAD volume of every region.
std::vector<double> volumeDeviations(const mesh::Mesh& mesh, const model::Model& model);

/// Mean edge length of the triangles on each model face (0 where it has none).
std::vector<double> meanEdgeLengthOnFaces(const mesh::Mesh& mesh, const model::Model& model);

/// The region bounded by each use of each model face, in the volume fill's format.
volume::FaceRegions faceRegionsOf(const model::Model& model);

/// Checks a volume mesh against its model: verify() passes; every model face has
/// triangles; each boundary triangle has as many tets as the face has region uses (1 for a
/// boundary face, 2 for an interface or embedded face) and they lie in those regions; every
/// region has tets. Returns one line per problem (empty: valid).
std::vector<std::string> checkAgainstModel(const mesh::Mesh& mesh, const model::Model& model);

/// Adds the sizes of an attribute set to surface options: the file's global size where
/// `surface.size` is 0; per face (face rule, else the smallest size of its regions) and per
/// edge, as constants where they are and as callbacks where they vary in space. Sizes
/// already in `surface.faceSizes` / `edgeSizes` are kept.
void applyAttributeSizes(const std::shared_ptr<const attrib::AttributeSet>& attributes,
                         const model::Model& model, surface::SurfaceOptions& surface);

/// Runs the pipeline. Throws Error(Meshing) naming the stage if a stage fails or if the
/// result does not pass checkAgainstModel (an invalid mesh is never returned).
PipelineResult runPipeline(const model::Model& model, const PipelineOptions& options,
                           const Logger& log = Logger());

}  // namespace galm::driver
