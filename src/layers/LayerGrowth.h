#pragma once
/// \file LayerGrowth.h
/// The layer stage of the Generalized Advancing Layers Method (thesis ch. 4-7): boundary
/// layers grown from the layered face uses of the surface mesh into their regions.
///
///  1. Face-use subsets at every vertex (5.4, 5.5): one straight interior growth curve per
///     subset (5.7) in the most visible direction of its face uses, nodes at the spacing
///     law's heights (5.8). Several subsets at convex edges and corners.
///  2. Columns (LayerCells.h) on every layered mesh face use and blends between them
///     (LayerConstructs.h): edge blends with the extra curves of wide blends, vertex blends.
///  3. Where a layered face meets a face without layers in the same region, the curves
///     there are boundary growth curves on that face (5.6, BoundaryCurves.h): the layers
///     run on along it, and the face is retriangulated around their footprint (7.6,
///     FaceRetriangulation.h). Only where the checks reject the face, or its
///     retriangulation is refused (then the face is *peeled*: its curves are grown again
///     without it), do the layers end (Fig. 7.15): the curves there get no layers and their
///     neighbours at most as many as fit under a slope from them (7.8).
///  4. Validity (6.2): every cell checked tet by tet, repaired by smoothing, shrinking and
///     pruning (ch. 6) until all are valid.
///  5. The tets of every cell, and the faces left on top for the volume fill.
///
///  6. Collisions (8.1): the exposed faces are checked against each other and the faces
///     without layers; where they cross, the curves involved are shrunk (with gradation),
///     then pruned, until none do.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "attrib/AttributeSet.h"
#include "attrib/SpacingLaws.h"
#include "common/EntityId.h"
#include "common/Vec.h"
#include "layers/BoundaryCurves.h"
#include "layers/FaceRetriangulation.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthCurveRepair.h"
#include "layers/LayerCollisionRepair.h"
#include "layers/FillSizing.h"
#include "layers/LayerProximity.h"
#include "layers/LayerConstructs.h"
#include "layers/GrowthDirection.h"
#include "layers/MeshManifolds.h"
#include "layers/PrismTemplates.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// The layers asked for on a model face use, evaluated at a point of its face: nullopt if
/// the use has no layers. Whether a use is layered at all is decided at its face's
/// centroid, so the answer must not switch between some and none across one face. It is
/// called from several threads at once (the growth curves are made in parallel).
using LayerSpecSource = std::function<std::optional<attrib::LayerStack>(FaceUse, const Vec3&)>;

/// The layer specifications of an attribute set (layersOf + stackAt). The set must outlive
/// the returned function.
LayerSpecSource layerSpecsOf(const attrib::AttributeSet& attributes);

/// Options of the layer stage.
struct LayerOptions {
  SubsetOptions subsets;  ///< the convex-edge tolerance of the face-use subset rule (5.5)
  GrowthDirectionOptions direction;  ///< max-min growth direction (5.7)
  PrismCheckOptions prisms;          ///< prism validity, largest dihedral 174 deg (6.2.3)
  BlendOptions blends;               ///< extra growth curves in wide blends (eq. 7.2)
  RepairOptions repair;              ///< smoothing, shrinking, pruning (ch. 6)
  ProximityOptions proximity;        ///< layers thinned to fit the gap to the opposite wall
  /// The surface refined where the layers leave the fill too thin a slab (FillSizing.h;
  /// applied by the pipeline, before the layers, on the first surface mesh).
  FillSizingOptions fillSizing;
  /// Layer tops closer to another exposed face than this share of their longest edge
  /// count as colliding (8.1): the fill could only put folded tets in such a gap.
  double clearance = 0.04;
  /// Where layers end at faces without layers (Fig. 7.15): a curve at distance d from the
  /// nearest curve without layers keeps only the layers below endSlope * d.
  double endSlope = 1.0;
  /// The layer stage prunes with a 45-degree slope besides the thesis' one layer per
  /// ring (PruneOptions::maxSlopeDeg), so a pruned corner does not thin a whole wing; only
  /// next to curves that kept their requested total (not in gaps the stack had to fit).
  double pruneSlopeDeg = 45.0;
  BoundaryCurveOptions boundaryCurves;   ///< growth curves on faces without layers (5.6)
  RetriangulationOptions retriangulation;  ///< of those faces around the layers (7.6)
};

/// A triangle left on top of the layers: one side is a layer tet, the other the cavity.
struct ExposedFace {
  mesh::Entity face;    ///< the top triangle of the last layer (classified on the region)
  int region = -1;      ///< the model region the cavity side belongs to
  /// +1 if the triangle's right-hand normal (its stored vertex order) points away from the
  /// layers, into the cavity; -1 if it points into the layers.
  int cavitySide = +1;
};

/// One layered mesh face use and the growth curves its prisms stand on.
struct LayeredFaceUse {
  FaceUse use;                 ///< the model face use
  mesh::Entity triangle;       ///< the surface triangle
  std::array<int, 3> curves{}; ///< curve indices, counter-clockwise seen from the layers
};

/// Counts of what the layer stage built and repaired (the report's totals).
struct LayerCounts {
  int growthCurves = 0;     ///< all curves, extra blend curves included
  int blendCurves = 0;      ///< extra growth curves of wide blends (eq. 7.2)
  int edgeBlends = 0;       ///< mesh edges with a blend between their two prism stacks
  int vertexBlends = 0;     ///< mesh vertices with a vertex blend (3 or more subsets)
  int blendTriangles = 0;   ///< curve triangles of blends (each a stack of blend cells)
  int transitionCells = 0;  ///< cells with a curve already at its top node (7.8), any kind
  int transitionsTypeI = 0;   ///< of them, two of three curves clamped: one tet
  int transitionsTypeII = 0;  ///< of them, one of three curves clamped: a pyramid, two tets
  int smoothedCurves = 0;   ///< curves whose direction smoothing changed (6.3)
  int shrunkCurves = 0;     ///< curves lowered by shrinking or its gradation (6.4)
  int prunedCurves = 0;     ///< curves that lost layers to pruning (6.5)
  int endedCurves = 0;      ///< curves with fewer layers to end at unlayered faces (Fig. 7.15)
  int collisionCurves = 0;  ///< curves lowered or pruned because exposed faces crossed (8.1)
  int thinnedCurves = 0;    ///< curves thinned to fit the gap to the opposite wall
  int convergedCurves = 0;  ///< curves thinned below the height where neighbours converge
  /// Curves at junctions with a face without layers, by the outcome of 5.6's checks
  /// (index: JunctionCheck); [Accepted] are the boundary growth curves.
  std::array<int, kJunctionChecks> junctionCurves{};
  int retriangulatedFaces = 0;  ///< faces without layers retriangulated around layers (7.6)
  int footprintTriangles = 0;   ///< layer faces taken into those faces' surface meshes
};

/// What the layer stage made.
struct LayerResult {
  /// Every growth curve: the curve of each face-use subset at each vertex, then the extra
  /// curves of wide blends. Nodes and `layers` are as built (after repair and ending).
  std::vector<GrowthCurve> curves;
  /// The layer stack asked for at each curve's base (before repair, ending, transitions).
  std::vector<attrib::LayerStack> requested;
  /// Mesh vertices of each curve's nodes (entry 0 is the base vertex), parallel to curves.
  std::vector<std::vector<mesh::Entity>> nodeVertices;
  std::vector<LayeredFaceUse> faceUses;  ///< every layered mesh face use
  /// Per curve: number of curves at its base vertex that carry prisms (face-use subsets),
  /// for the report's growth curves per vertex; 0 for extra blend curves.
  std::vector<int> curvesAtBase;
  /// Per curve: true for the extra curves of wide blends.
  std::vector<char> isBlendCurve;
  /// Per curve: the height that ending the layers at faces without layers allows there
  /// (Fig. 7.15; 0 on the edge itself, +infinity far from such faces). The report counts
  /// a curve as thinned only below this and the requested total.
  std::vector<double> endingLimit;
  int layeredTriangles = 0;  ///< mesh face uses layers were grown from
  int prisms = 0;            ///< full boundary layer prisms on face uses (3 tets each)
  int layerTets = 0;         ///< all tets made by the layer stage
  int layerCells = 0;        ///< cells with tets: prisms, blend and transition cells
  LayerCounts counts;        ///< blends, transitions and repairs
  CollisionRepairStats collisions;  ///< what the collision check and repair did (8.3)
  /// Layer index (0 = at the wall) of each tet, by tet index; -1 for tets not made here.
  std::vector<int> layerOfTet;
  /// Every layer cell that is a prism (three tets on six distinct nodes, all three curves
  /// rising: the face uses' prisms, and blend cells above their base), by its vertices in
  /// Topology.h's prism order (bottom counter-clockwise seen from the layers, then the top
  /// above it), with its layer index. The hybrid merge's input (HybridCells.h).
  std::vector<std::pair<std::array<mesh::Entity, 6>, int>> prismCells;
  std::vector<ExposedFace> exposed;  ///< faces left on top of the layers for the volume fill
  /// Model face uses that got layers (sorted): their triangles are not cavity faces.
  std::vector<FaceUse> layeredUses;
  /// Per curve: -1 away from junctions; else the JunctionCheck outcome of its subset.
  std::vector<int> junction;
  /// Per curve: the face without layers it borders at a junction (-1 if none).
  std::vector<int> junctionFace;
  /// Per curve: the curve of another region it was merged into (a wall continuing across
  /// an interface face: one shared curve on the face), or -1; a merged curve has no layers.
  std::vector<int> sharedWith;
  /// Triangles of faces without layers that are faces of layer tets (the footprint, 7.6),
  /// with the side of the face their layer tet is on: that side is not cavity.
  std::vector<std::pair<mesh::Entity, int>> footprint;
  /// Faces whose retriangulation was refused, with why (their layers end there instead).
  std::vector<std::pair<int, std::string>> peeledFaces;
};

/// True if some model face use gets layers from `specs` (evaluated at face centroids).
bool anyLayeredUse(const model::Model& model, const LayerSpecSource& specs);

/// Grows the boundary layers from the surface mesh into the regions, adding the nodes as
/// vertices classified on their region and the layer tets (classified likewise) to `mesh`.
/// Throws Error(Meshing) naming the model face or vertex where layers cannot be built (a
/// layered face without a layer spec at a vertex, a blend that cannot be closed), before
/// any entity is added.
LayerResult growLayers(mesh::Mesh& surface, const model::Model& model,
                       const LayerSpecSource& specs, const LayerOptions& options = {});

}  // namespace galm::layers
