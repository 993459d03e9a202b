#pragma once
/// \file FaceRetriangulation.h
/// Model face retriangulation (thesis 7.6): the faces of the layer cells that lie on a
/// model face without layers (the sides of the prisms over a junction edge whose growth
/// curves run on that face, BoundaryCurves.h, and of their blends and transitions: the
/// *footprint*) are taken into the face's surface mesh in place of the triangles they
/// overlap.
///
/// The thesis recovers the footprint's outer edges in the surface mesh by vertex
/// insertion, collapses and swaps. galm instead re-triangulates the overlapped patch as
/// a whole, which gives the same result (a conforming surface mesh whose triangles either
/// are footprint faces or lie outside the footprint) with one robust step:
///
///  1. The *cavity*: the face's triangles at the junction's wall vertices, grown across
///     the face's mesh edges by every triangle that overlaps the footprint or comes closer
///     to it than `clearance` of its own size (so no sliver is left against it).
///  2. A local chart: the tangent plane of the footprint's mean normal (real space, as the
///     thesis' checks use, not the face's parameters, which may be distorted); refused
///     where a cavity or footprint triangle does not project with its orientation.
///  3. A constrained Delaunay triangulation (CGAL) of the footprint's vertices, the
///     cavity's border and the cavity's interior vertices that stay clear of the
///     footprint, constrained by the footprint's outline and the cavity's border; its
///     triangles between the two (by parity across those constraints from the outside,
///     not by point tests) are the new face triangles. Refused unless every
///     constraint is an edge of it and the fill and the footprint tile the cavity exactly
///     (areas in the chart), and no new triangle is flat: one with an angle over
///     `maxFillAngleDeg` is remade with its widest vertex dropped (a vertex of the face) or
///     the cavity grown around it (a vertex of its border), a few times; over
///     `flatFillAngleDeg` at the end refuses the face.
///
/// A refused face is reported: the caller peels its layers back to the ending rule.
/// Nothing here changes the mesh until applyFacePlans.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "common/Thresholds.h"
#include "layers/GrowthCurve.h"
#include "layers/LayerCells.h"
#include "layers/LayerConstructs.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// A face of the layer cells that lies on a model face without layers.
struct FootprintTriangle {
  std::array<NodeKey, 3> keys;  ///< corners, ordered along the model face's +1 normal
  int face = -1;                ///< the model face
  int side = +1;  ///< the side of the face the layer tet is on; 0: layer tets on both sides
};

/// The footprint faces of all cells: the faces of exactly one layer tet (or of two, of
/// different regions: layers continuing across an interface face) whose corners all lie in
/// the closure of one model face, at least one of them a node of a boundary growth curve on
/// that face.
std::vector<FootprintTriangle> findFootprint(const mesh::Mesh& mesh, const model::Model& model,
                                             const std::vector<GrowthCurve>& curves,
                                             const std::vector<CurveTriangle>& triangles);

/// Options of the retriangulation.
struct RetriangulationOptions {
  /// A face triangle closer to the footprint than this share of its mean edge length is
  /// re-made too, and an interior vertex that close is dropped (no sliver against it).
  double clearance = 0.3;
  /// Largest angle of a new face triangle (degrees): a flatter one is remade by dropping
  /// or growing around its widest vertex, up to `attempts` tries.
  double maxFillAngleDeg = 160.0;
  /// An angle over this (degrees) after the last try refuses the face (nearly degenerate:
  /// TetGen cannot take it).
  double flatFillAngleDeg = kFlatDihedralDeg;
  int attempts = 8;  ///< tries per face (see maxFillAngleDeg)
};

/// The new triangulation of the patch of one model face around its footprint.
struct FacePlan {
  int face = -1;                                 ///< the model face
  std::vector<mesh::Entity> removedTriangles;    ///< the cavity's triangles
  std::vector<mesh::Entity> removedVertices;     ///< its interior vertices not kept
  std::vector<std::array<NodeKey, 3>> fill;      ///< new triangles, +1 oriented
  std::vector<FootprintTriangle> footprint;      ///< the footprint faces on this face
};

/// Model edge retriangulation (7.2): the mesh of a model edge along which a boundary growth
/// curve runs (a curve on the edge of two faces without layers) is re-made from the curve's
/// base through its nodes to the first old vertex clear of its top.
struct EdgeChain {
  int edge = -1;                         ///< the model edge
  std::vector<NodeKey> chain;            ///< base, curve nodes, the old vertex kept
  std::vector<mesh::Entity> removed;     ///< old vertices of the edge under the curve
};

/// Plans for every face with a footprint, and the faces that were refused with why.
struct RetriangulationPlans {
  std::vector<FacePlan> plans;                        ///< by face, ascending
  std::vector<EdgeChain> edges;                       ///< model edges re-made (7.2)
  std::vector<std::pair<int, std::string>> refused;   ///< (face, reason)
};

/// Plans the retriangulation of every model face with footprint triangles; `curves`
/// holds the node positions the layer vertices will have (on the faces). A face whose new
/// triangles would cross the surface the plans make is refused (RetriangulatedSurface.h);
/// where any face is refused, `plans` and `edges` are empty (the caller peels and plans
/// again).
RetriangulationPlans planFaceRetriangulation(const mesh::Mesh& mesh, const model::Model& model,
                                             const std::vector<GrowthCurve>& curves,
                                             const std::vector<FootprintTriangle>& footprint,
                                             const RetriangulationOptions& options = {});

/// The mesh vertex of a node key (base vertices exist; curve nodes are made by the caller).
using VertexOfKey = std::function<mesh::Entity(const NodeKey&)>;

/// Carries out the plans: removes the cavities' triangles (and the edges and vertices left
/// unused), re-makes the model edges' chains, then adds the footprint and fill triangles
/// classified on their faces. The cavity triangles must have no tets yet. Returns every
/// footprint triangle made, with the side of its layer tet (0: both).
std::vector<std::pair<mesh::Entity, int>> applyFacePlans(mesh::Mesh& mesh,
                                                         const RetriangulationPlans& plans,
                                                         const VertexOfKey& vertexOf);

}  // namespace galm::layers
