#pragma once
/// \file GrowthCurve.h
/// The growth curve C_j^i of the thesis (5.1-5.2): the curve along which the nodes of the
/// boundary layers grow from a boundary mesh vertex M_i^0, shared by one face-use subset
/// {F_j^i} at that vertex. Node p_{j,k}^i is the k-th node; node 0 is the base vertex itself
/// and layer l lies between nodes l and l+1 (the thesis' indexing, 6.3.1 and 7.3), so a
/// stack of n layers has n + 1 nodes.
///
/// Interior growth curves (the only kind grown into regions, 5.7) are straight and have
/// every node but the first classified on the model region; boundary growth curves (5.6)
/// keep a classification per node on model edges or faces, which is why it is stored per
/// node rather than per curve.

#include <vector>

#include "attrib/SpacingLaws.h"
#include "common/EntityId.h"
#include "common/Vec.h"
#include "mesh/Mesh.h"

namespace galm::layers {

/// A growth curve C_j^i: base vertex, the face-use subset it serves, and its nodes.
struct GrowthCurve {
  mesh::Entity base;                     ///< M_i^0, the base mesh vertex
  int subset = -1;                       ///< index j of the face-use subset {F_j^i} at base
  attrib::LayerStack layers;             ///< the layer stack the nodes were placed with
  std::vector<Vec3> nodes;               ///< p_{j,0} .. p_{j,n}: node 0 is the base point
  std::vector<EntityId> classification;  ///< model entity of each node (same size as nodes)

  /// Number of layers the curve carries (nodes - 1, 0 for a curve without nodes).
  int layerCount() const { return nodes.empty() ? 0 : int(nodes.size()) - 1; }
  /// Interior growth curve: every node after the first classified on a model region.
  bool isInterior() const;
  /// Boundary growth curve: every node classified on the model boundary (dim < 3).
  bool isBoundary() const;
  /// Vector from the first to the top node (v_j^i of 6.3.1; zero without layers).
  Vec3 span() const;
};

/// Nodes of a straight growth curve: node 0 = base, node k + 1 = base + h_k * direction with
/// h_k = layers.heights()[k] (t_0 + ... + t_k, 5.8). `direction` is normalised here so that
/// node heights are the requested layer heights; throws Error(Internal) if it is zero
/// or not finite.
std::vector<Vec3> placeStraightNodes(const Vec3& base, const Vec3& direction,
                                     const attrib::LayerStack& layers);

/// An interior straight growth curve (5.7): nodes by placeStraightNodes, node 0 classified
/// like its base vertex (`baseOn`), the others on `region` (must be a model region).
GrowthCurve makeInteriorGrowthCurve(mesh::Entity base, const Vec3& basePoint, EntityId baseOn,
                                    int subset, const Vec3& direction,
                                    const attrib::LayerStack& layers, EntityId region);

/// The stack `s` with total thickness at most `limit`: with its first height and count if
/// they fit (the geometric ratio re-solved, upper layers thinner), else with its first
/// height and as many uniform layers as fit, else one layer of thickness `limit` if that
/// is at least half the first height, else no layer. Returns s itself if it fits.
attrib::LayerStack limitTotal(const attrib::LayerStack& s, double limit);

/// Lowers growth curve c (straight, with layers) to total height `total` with limitTotal:
/// the stack is taken from its node spacing and the nodes re-placed along its direction;
/// nodes past the new count are dropped (a pruning of the top).
void thinGrowthCurve(GrowthCurve& c, double total);

}  // namespace galm::layers
