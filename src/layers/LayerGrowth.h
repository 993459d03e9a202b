#pragma once
/// \file LayerGrowth.h
/// The layer stage of the Generalized Advancing Layers Method (thesis ch. 4, 7.1, 7.7) in
/// its first form: boundary layers grown from closed, smooth layered walls. Per boundary
/// vertex of a layered face use one straight interior growth curve (5.7) in the most
/// visible direction of its face uses, nodes at the spacing law's heights (5.8); per
/// layered mesh face use and layer one prism between the curves' nodes l and l + 1, split
/// into three tets by the vertex-ID rule (7.7). The top faces of the last layer are the
/// exposed faces that bound, with the unlayered model faces, the cavity left for the
/// volume fill.
///
/// Not implemented yet (clear Error(Meshing), never an invalid mesh): several face-use
/// subsets at a vertex (convex edges: blends, ch. 6), different layer counts around a
/// vertex (transitions, issue 4), layered faces next to faces without layers (boundary
/// growth curves, 5.6), and invalid prisms (smoothing and shrinking, 6.2-6.3).

#include <functional>
#include <optional>
#include <vector>

#include "attrib/AttributeSet.h"
#include "attrib/SpacingLaws.h"
#include "common/EntityId.h"
#include "common/Vec.h"
#include "layers/GrowthCurve.h"
#include "layers/GrowthDirection.h"
#include "layers/MeshManifolds.h"
#include "layers/PrismTemplates.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// The layers asked for on a model face use, evaluated at a point of its face: nullopt if
/// the use has no layers. Whether a use is layered at all is decided at its face's
/// centroid, so the answer must not switch between some and none across one face.
using LayerSpecSource = std::function<std::optional<attrib::LayerStack>(FaceUse, const Vec3&)>;

/// The layer specifications of an attribute set (layersOf + stackAt). The set must outlive
/// the returned function.
LayerSpecSource layerSpecsOf(const attrib::AttributeSet& attributes);

/// Options of the layer stage.
struct LayerOptions {
  SubsetOptions subsets;  ///< the convex-edge tolerance of the face-use subset rule (5.5)
  GrowthDirectionOptions direction;  ///< max-min growth direction (5.7)
  PrismCheckOptions prisms;          ///< prism validity, largest dihedral 174 deg (6.2.3)
};

/// A triangle left on top of the layers: one side is a layer tet, the other the cavity.
struct ExposedFace {
  mesh::Entity face;    ///< the top triangle of the last layer (classified on the region)
  int region = -1;      ///< the model region the cavity side belongs to
  /// +1 if the triangle's right-hand normal (its stored vertex order) points away from the
  /// layers, into the cavity; -1 if it points into the layers.
  int cavitySide = +1;
};

/// What the layer stage made.
struct LayerResult {
  std::vector<GrowthCurve> curves;  ///< one per layered boundary vertex, by vertex index
  /// Mesh vertices of each curve's nodes (entry 0 is the base vertex), parallel to curves.
  std::vector<std::vector<mesh::Entity>> nodeVertices;
  int layeredTriangles = 0;  ///< mesh face uses layers were grown from
  int prisms = 0;            ///< boundary layer prisms (layeredTriangles x layers)
  int layerTets = 0;         ///< tets made from them (3 per prism)
  /// Layer index (0 = at the wall) of each tet, by tet index; -1 for tets not made here.
  std::vector<int> layerOfTet;
  std::vector<ExposedFace> exposed;  ///< top faces of the last layer
  /// Model face uses that got layers (sorted): their triangles are not cavity faces.
  std::vector<FaceUse> layeredUses;
};

/// True if some model face use gets layers from `specs` (evaluated at face centroids).
bool anyLayeredUse(const model::Model& model, const LayerSpecSource& specs);

/// Grows the boundary layers from the surface mesh into the regions, adding the nodes as
/// vertices classified on their region and the layer tets (classified likewise) to `mesh`.
/// Throws Error(Meshing) naming the model face or vertex for what is not implemented yet
/// (see the file comment) or an invalid prism, before any entity is added.
LayerResult growLayers(mesh::Mesh& surface, const model::Model& model,
                       const LayerSpecSource& specs, const LayerOptions& options = {});

}  // namespace galm::layers
