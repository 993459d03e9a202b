#pragma once
/// \file LayerReport.h
/// The boundary layer report (issue: the per-face report): per layered model face use the
/// requested versus achieved first height, total thickness and layer count, the coverage,
/// the growth curves per vertex and the share of wall nodes whose first layer height is
/// within 20% of the request; then the totals of blends, transitions and repairs. Written
/// as JSON (the `layers` key of `galm mesh --report`) and as a readable table.
///
/// Definitions (per curve c): achieved first height |p_1 - p_0|, total |p_n - p_0|, count
/// n = layerCount(); a curve without layers has no first height or total. Per face use,
/// over the distinct non-blend curves of its triangles: requested = median of the curves'
/// requested stacks; achieved = min / median / max; coverage = area of the triangles whose
/// three curves all carry their requested count / area of all its triangles. A wall node
/// (a base vertex) meets the first-height tolerance if every non-blend curve at it used by
/// the face use (by any layered face use for the totals) has layers and a first height
/// within the tolerance of its requested first height.

#include <string>
#include <vector>

#include "common/EntityId.h"
#include "common/Vec.h"
#include "layers/LayerGrowth.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// Smallest, median and largest of a set of values (NaN for all three if the set is empty;
/// the median of an even count is the mean of the two middle values).
struct ValueRange {
  double min = 0;     ///< smallest value
  double median = 0;  ///< median value
  double max = 0;     ///< largest value
};

/// Smallest, mean and largest of a set of values (NaN if empty).
struct MeanRange {
  double min = 0;   ///< smallest value
  double mean = 0;  ///< arithmetic mean
  double max = 0;   ///< largest value
};

/// The report of one layered model face use.
struct FaceLayerReport {
  FaceUse use;                 ///< the model face use
  std::string name;            ///< the model face's name, "face_<id>" if it has none
  int triangles = 0;           ///< layered mesh face uses on it
  int curves = 0;              ///< distinct non-blend growth curves of its triangles
  double area = 0;             ///< area of its triangles (model units squared)
  double requestedFirst = 0;   ///< median requested first height t_0 of its curves
  double requestedTotal = 0;   ///< median requested total thickness T of its curves
  double requestedCount = 0;   ///< median requested layer count n of its curves
  ValueRange first;            ///< achieved first heights (curves with layers only)
  ValueRange total;            ///< achieved total thicknesses (curves with layers only)
  ValueRange count;            ///< achieved layer counts (0 for curves without layers)
  /// Share of its area in triangles whose three curves all carry their requested count.
  double coverage = 0;
  MeanRange curvesPerVertex;   ///< growth curves at each of its wall nodes (curvesAtBase)
  int wallNodes = 0;           ///< distinct base vertices of its non-blend curves
  int wallNodesWithinTolerance = 0;  ///< of those, with every first height within tolerance
  double firstHeightShare = 0;       ///< wallNodesWithinTolerance / wallNodes (1 if none)
  /// Share of its area in triangles with a thinned curve: one whose total is under 99% of
  /// its target (the requested total, or less where the layers end at a face without
  /// layers), lowered by the proximity rule, shrinking, pruning or the collision repair.
  double thinnedShare = 0;
};

/// A place where the layers were thinned: a growth curve's base and how low it is.
struct ThinnedPlace {
  Vec3 point;                ///< the curve's base point
  FaceUse use;               ///< a layered face use the curve serves
  double targetTotal = 0;    ///< the requested total (or the ending's bound, if lower)
  double total = 0;          ///< the achieved total
  int requestedCount = 0;    ///< the requested layer count
  int count = 0;             ///< the achieved layer count
};

/// The growth curves at one junction: a model edge (or, for edge -1, the model vertices)
/// between layered face uses and a model face without layers of the same region.
struct JunctionReport {
  int edge = -1;                 ///< model edge of the curves' bases (-1: model vertices)
  int face = -1;                 ///< the face without layers
  int curves = 0;                ///< curves at the junction
  /// Curves by the outcome of 5.6's checks (index: JunctionCheck); [Accepted] are the
  /// boundary curves on the face, [Retriangulation] the peeled ones.
  std::array<int, kJunctionChecks> byCheck{};
  int wallNodes = 0;             ///< their distinct base vertices
  int wallNodesWithinTolerance = 0;  ///< of those, with the first height within tolerance
};

/// The whole layer report: per face use, then the totals of the layer stage.
struct LayerReport {
  double tolerance = 0.2;              ///< relative first-height tolerance of the share
  std::vector<FaceLayerReport> faces;  ///< one per layered model face use, by use
  int wallNodes = 0;                   ///< distinct base vertices of all layered face uses
  int wallNodesWithinTolerance = 0;    ///< of those, with every first height within tolerance
  double firstHeightShare = 0;         ///< wallNodesWithinTolerance / wallNodes (1 if none)
  double coverage = 0;                 ///< area-weighted coverage over all layered faces
  double area = 0;                     ///< area of all layered triangles
  int layeredTriangles = 0;            ///< mesh face uses layers were grown from
  int prisms = 0;                      ///< full boundary layer prisms (3 tets each)
  int layerTets = 0;                   ///< all tets made by the layer stage
  LayerCounts counts;                  ///< blends, transitions and repairs
  CollisionRepairStats collisions;     ///< the collision check and repair (8.3)
  double thinnedShare = 0;             ///< area-weighted thinned share over all layered faces
  /// The thinned curves whose total is the smallest share of its target (up to
  /// kWorstPlaces, worst first; ties by curve order).
  std::vector<ThinnedPlace> worst;
  /// One row per junction with a face without layers, by (edge, face).
  std::vector<JunctionReport> junctions;
  /// Faces without layers whose retriangulation was refused (their layers end), with why.
  std::vector<std::pair<int, std::string>> peeledFaces;
  /// Wall vertices whose layers would have left the fill too thin a slab, where the
  /// surface was meshed again finer (FillSizing.h; set by the pipeline), and the smallest
  /// size asked there (0 if none).
  int fillRefinedVertices = 0;
  double fillRefinedSize = 0;
};

/// Returns `reportJson` with {"status": "failed", "reason": why} under the key "layers":
/// the layer stage failed and the mesh has none (`--allow-no-layers`).
std::string addLayerFailureToJson(const std::string& reportJson, const std::string& why);

/// Number of places the report lists in `worst`.
inline constexpr int kWorstPlaces = 10;

/// Computes the report of a layer stage result; `mesh` holds its triangles (for areas) and
/// `model` names the faces. `tolerance` is the relative first-height tolerance (0.2: 20%).
LayerReport makeLayerReport(const LayerResult& result, const mesh::Mesh& mesh,
                            const model::Model& model, double tolerance = 0.2);

/// The report as a JSON object (pretty-printed; non-finite numbers are null).
std::string toJson(const LayerReport& report);

/// Returns the JSON object `reportJson` with the layer report added under the key "layers"
/// (for `galm mesh --report`). Throws Error(Internal) if it is not a JSON object.
std::string addLayersToJson(const std::string& reportJson, const LayerReport& report);

/// The report as text: one aligned row per layered face use, then a totals block.
std::string toText(const LayerReport& report);

}  // namespace galm::layers
