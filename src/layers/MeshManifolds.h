#pragma once
/// \file MeshManifolds.h
/// Mesh manifolds at a boundary vertex (thesis 5.4, Def. 3.11) and their division into
/// face-use subsets that share one growth curve (5.5). No explicit use information is
/// stored in the mesh: the candidate face uses come from classification and the model's
/// face uses (5.4 step 1), adjacent uses are found through the common edge.
///
/// Angle convention (Fig. 5.7): the dihedral angle between two face uses sharing an edge is
/// the angle of the wedge of space between them *inside the region they bound*, in (0, 2pi]:
/// pi where they are coplanar, < pi at a concave ("inside") corner of the region, > pi at a
/// convex corner, and 2pi between a face use and its mate (the manifold wrapping around the
/// free edge of an embedded face). The region lies on the side a use's normal points to
/// (EntityId.h: a use bounds the region on its side).

#include <functional>
#include <numbers>
#include <vector>

#include "common/EntityId.h"
#include "layers/MeshFaceUse.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::layers {

/// Which model face uses carry boundary layers. An empty function means every use that
/// bounds a region.
using UsablePredicate = std::function<bool(FaceUse)>;

/// Options of the face-use subset rule (5.5).
struct SubsetOptions {
  /// Convex-edge tolerance eps (radians, pi < eps <= 2pi): an edge between consecutive uses
  /// of a manifold is convex if their dihedral angle exceeds eps. Default pi + 30 degrees:
  /// a single growth curve still sees both faces with prism side angles under ~75 degrees,
  /// while a box corner seen from outside (3pi/2) or a free edge (2pi) is split.
  double convexEpsilon = std::numbers::pi + std::numbers::pi / 6;
};

/// The model face use of a mesh face use: {face(tri), side} (boundary triangles are oriented
/// along their model face's +1 normal). The triangle must be classified on a model face.
FaceUse modelUseOf(const mesh::Mesh& mesh, MeshFaceUse use);

/// True if the mesh face use is a candidate of 5.4 step 1: its triangle is classified on a
/// model face, the model use bounds a region, and `usable` (if set) accepts the use.
bool isCandidateUse(const mesh::Mesh& mesh, const model::Model& model, MeshFaceUse use,
                    const UsablePredicate& usable);

/// The unique dihedral angle (Fig. 5.7) in (0, 2pi] between face uses a and b that share an
/// edge at `vertex`, measured from a's half-plane towards the side a's normal points to
/// (inside the region a bounds) until b's half-plane. 2pi when b is a's mate. Throws an
/// internal error if the triangles share no edge at the vertex.
double faceUseDihedral(const mesh::Mesh& mesh, mesh::Entity vertex, MeshFaceUse a,
                       MeshFaceUse b);

/// The mesh edge across which the manifold traversal leaves use `use` at `vertex` (5.4
/// step 5, M_nxt: the edge of the use's loop that ends at the vertex).
mesh::Entity nextEdgeOf(const mesh::Mesh& mesh, mesh::Entity vertex, MeshFaceUse use);

/// The face use that follows `use` in its mesh manifold at `vertex` (5.4 step 6, the four
/// cases of Fig. 5.6), whether or not it is a candidate: the only other boundary triangle
/// on the edge (model face, 2-manifold model edge), the radially closest use on the side
/// `use` faces (non-manifold model edge), or the use mate (free edge).
MeshFaceUse nextUseOf(const mesh::Mesh& mesh, mesh::Entity vertex, MeshFaceUse use);

/// The mesh manifolds at `vertex` (5.4 steps 1-7). Each starts from the smallest
/// (triangle index, side) candidate not yet assigned, so the order is deterministic. A
/// traversal that reaches a use that is not a candidate (a face without layers, or a use
/// bounding no region) ends there: the manifold is then the maximal open run of candidate
/// uses through the start, in traversal order, with `closed` false.
std::vector<MeshManifold> findMeshManifolds(const mesh::Mesh& mesh, const model::Model& model,
                                            mesh::Entity vertex,
                                            const UsablePredicate& usable = {});

/// Dihedral angles between consecutive uses of a manifold: entry i is between uses i and
/// i+1; a closed manifold has one more, between the last use and the first.
std::vector<double> manifoldDihedrals(const mesh::Mesh& mesh, const MeshManifold& manifold);

/// The face-use subsets of one manifold (5.5): split at every convex edge; a closed
/// manifold with exactly one convex edge is bisected (by the angle the uses subtend at the
/// vertex) into two subsets; a manifold without convex edges is one subset. Subsets list
/// consecutive uses in traversal order; each is tagged with `manifoldIndex`.
std::vector<FaceUseSubset> findFaceUseSubsets(const mesh::Mesh& mesh,
                                              const MeshManifold& manifold, int manifoldIndex,
                                              const SubsetOptions& options = {});

/// The face-use subsets at one vertex, one growth curve each: the subsets of every mesh
/// manifold at the vertex, manifold by manifold (Axiom 5.1 gives at least one per manifold).
std::vector<FaceUseSubset> growthCurveSubsets(const mesh::Mesh& mesh, const model::Model& model,
                                              mesh::Entity vertex,
                                              const UsablePredicate& usable = {},
                                              const SubsetOptions& options = {});

/// growthCurveSubsets for every mesh vertex of a candidate face use, by vertex index; the
/// vertices are taken in parallel, so `usable` may be called from several threads at once.
std::vector<FaceUseSubset> growthCurveSubsetsOfMesh(const mesh::Mesh& mesh,
                                                    const model::Model& model,
                                                    const UsablePredicate& usable = {},
                                                    const SubsetOptions& options = {});

}  // namespace galm::layers
