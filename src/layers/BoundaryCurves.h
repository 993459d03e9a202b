#pragma once
/// \file BoundaryCurves.h
/// Boundary growth curves (thesis 5.6): where a layered face-use subset at a mesh vertex on
/// a model edge or vertex borders a model face without layers of the same region (a
/// symmetry plane, an inlet, a floor), the growth curve is first tried *on that face*, so
/// that the layers run on along it instead of ending. Its nodes lie on the face at the
/// layer spec's heights measured along the face; the prisms at the junction then have a
/// side on the face, which the face's retriangulation (FaceRetriangulation.h, 7.6) takes
/// into its surface mesh.
///
/// The candidate entity is the lowest-order one the subset borders: one model face. The
/// checks of 5.6, as far as they apply to a face:
///  (a) the face has no layers into this region (it would grow its own);
///  (b) the growth direction has a component along the face (its projection onto the
///      face's tangent plane is not nearly zero);
///  (c) the subset borders the face through a mesh edge of its uses on a model edge of
///      the face (found in the traversal of the vertex's face uses, 5.4);
///  (e) the estimated dihedral angle between the subset's half-plane and the face's half
///      tangent plane (Fig. 5.9) is below `maxDihedralDeg`, and every use sees the
///      direction;
///  (f) the top node's closest point on the trimmed face is where the straight line puts
///      it, so no node is forced onto the face's boundary.
/// A subset at a model vertex bordering two faces without layers gets a curve on their
/// common model edge (the lowest-order entity, 7.2), along the edge's tangent, with the same
/// checks against both faces; the edge's mesh is then retriangulated (FaceRetriangulation.h).
/// Where the checks reject every entity, the old ending rule (layers tapered to zero there)
/// applies.

#include <string>
#include <vector>
#include <set>

#include "attrib/SpacingLaws.h"
#include "common/EntityId.h"
#include "common/Vec.h"
#include "layers/MeshFaceUse.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// The outcome of trying a boundary growth curve at a junction (5.6): accepted, or the
/// check that rejected the face.
enum class JunctionCheck {
  Accepted,         ///< a boundary growth curve on the face
  Disabled,         ///< boundary growth curves are switched off (LayerOptions)
  VertexOnly,       ///< the face without layers touches the vertex but borders no use
  TwoFaces,         ///< borders two faces without layers with no common model edge
  AlongFace,        ///< (b) the direction has no component along the face
  Angle,            ///< (e) estimated dihedral angle too wide, or a use cannot see it
  OffFace,          ///< (f) the top node would leave the trimmed face
  Retriangulation,  ///< 7.6 peeled to an ending: the face or a layer cell on the curve failed
  CurvedEdge,       ///< (f) a curve on a model edge that turns under it (see below)
  Interference,     ///< (g) the other region's layers on the interface face differ here
  /// (e) wider than a boundary curve allows, but the face continues the wall nearly flat:
  /// the curve stays interior and the layers' side stands on the face (not ended).
  WideAngle,
};

/// Number of JunctionCheck values (for per-check counts).
constexpr int kJunctionChecks = 11;

/// A short name of a check ("accepted", "two faces", "angle", ...).
const char* nameOf(JunctionCheck check);

/// Options of the boundary growth curves.
struct BoundaryCurveOptions {
  bool enabled = true;  ///< try boundary growth curves at all (false: layers end there)
  /// (e) Largest estimated dihedral angle between the layered half-plane and the face's
  /// half tangent plane inside the region: wider, the prisms on the face would be nearly
  /// flat. Wider at a vertex on a model edge with one face beyond it, the curve is the
  /// interior one (JunctionCheck::WideAngle): the face continues the wall at more than
  /// this, so the interior direction leans away from it, and the layers' side, standing on
  /// the face along the edge, makes no cell flatter than the wall's own. Elsewhere the
  /// layers end there.
  double maxDihedralDeg = 150.0;
  /// (e) Every use of the subset must see the direction on the face: d . n > this.
  double minVisibility = 0.1;
  /// (f) The top node may lie this share of its height off its closest point on the face
  /// (the sag of a curved face under a straight line; more means it left the face).
  double offFaceFraction = 0.1;
  /// Boundary curves of two regions at one vertex on one (interface) face whose directions
  /// differ by less than this (degrees) are one curve shared by both regions.
  double sharedCurveDeg = 15.0;
  /// A curve on a model edge is grown only where the edge turns by less than this
  /// (degrees) under it: on a curved edge its closely spaced first nodes make nearly
  /// straight angles, and the faces' triangles between them would be flat.
  double maxEdgeTurnDeg = 0.05;
};

/// A boundary growth curve chosen for a subset, or why none was.
struct JunctionChoice {
  JunctionCheck check = JunctionCheck::VertexOnly;  ///< Accepted or the rejecting check
  int face = -1;                    ///< the model face the curve lies on (or was tried)
  int edge = -1;                    ///< for a curve on a model edge: that edge
  std::vector<int> faces;           ///< the faces without layers it borders
  Vec3 direction = Vec3::Zero();    ///< unit direction tangent to the face at the base
  double dihedralDeg = 0;           ///< the estimated dihedral angle (e)
};

/// The model faces without layers into `region` that border `subset` at its vertex: faces
/// whose mesh face use comes right before or after one of the subset's uses in the
/// traversal around the vertex (5.4), sorted.
std::vector<int> borderingUnlayeredFaces(const mesh::Mesh& mesh, const model::Model& model,
                                         const FaceUseSubset& subset, int region,
                                         const std::set<FaceUse>& layered);

/// Tries a boundary growth curve for `subset` (its uses grow into `region`; `growth` is
/// its interior growth direction, `stack` its layer stack) by the checks above.
JunctionChoice chooseBoundaryCurve(const mesh::Mesh& mesh, const model::Model& model,
                                   const FaceUseSubset& subset, int region,
                                   const std::set<FaceUse>& layered, const Vec3& growth,
                                   const attrib::LayerStack& stack,
                                   const BoundaryCurveOptions& options = {});

/// The model faces whose closure holds model entity `on` (a face: itself; an edge: the
/// faces it bounds; a vertex: the faces of its edges), sorted.
std::vector<int> facesAround(const model::Model& model, EntityId on);

/// True if model entity `on` lies in the closure of model face `face`.
bool inClosureOfFace(const model::Model& model, EntityId on, int face);

}  // namespace galm::layers
