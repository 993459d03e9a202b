#pragma once
/// \file Modify.h
/// Local mesh modifications of thesis Appendix A: edge, face and region split (A.1-A.3),
/// edge swap on surfaces and in volumes (A.4), edge collapse (A.5) and vertex repositioning
/// (A.6), with the topological rules given there and geometric validity (A.7) decided by
/// robust orientation predicates. Each operation first checks, then changes: a refused
/// operation (returns nullopt/false) leaves the mesh untouched.

#include <functional>
#include <optional>

#include "mesh/Mesh.h"

namespace galm::mesh {

/// Geometry of the model entities that vertices are classified on, so that the mesh can
/// move vertices along them without depending on the model layer.
class EntityGeometry {
 public:
  virtual ~EntityGeometry() = default;
  /// Point of model entity `on` (an edge or a face) at parameters `param`.
  virtual Vec3 point(EntityId on, const Vec2& param) const = 0;
  /// Periods of `on` in u and v (0 where not periodic).
  virtual Vec2 period(EntityId on) const = 0;
};

/// Tolerances shared by the modifications.
struct ModifyOptions {
  /// Surface meshes (triangles without regions): a new triangle may not turn its normal by
  /// more than this many degrees from the triangles it replaces (A.7, criterion 3).
  double maxNormalTurnDegrees = 30.0;
  /// Edge swap: accept only if the worst element quality improves (else any valid result).
  bool swapRequiresImprovement = true;
  /// Vertex repositioning: number of bisections towards the current position (A.6).
  int maxBisections = 4;
  /// Edge swap in a volume: whether a new edge between these two vertices may be made
  /// (unset: any). Retriangulations with a refused edge are not considered.
  std::function<bool(Entity, Entity)> allowNewEdge;
};

/// Edge split (A.1): a new vertex at x (parameters `param` on the edge's model entity)
/// splits the edge, its faces and their regions; new entities inherit the classification of
/// the entity they split. Refused if an element would get non-positive volume or a surface
/// triangle would turn. Returns the new vertex.
std::optional<Entity> splitEdge(Mesh& mesh, Entity edge, const Vec3& x, const Vec2& param,
                                const ModifyOptions& options = {});

/// Face split (A.2): a new vertex inside triangle `face` makes 3 faces and splits each of its
/// regions into 3. Returns the new vertex.
std::optional<Entity> splitFace(Mesh& mesh, Entity face, const Vec3& x, const Vec2& param,
                                const ModifyOptions& options = {});

/// Region split (A.3): a new vertex inside tet `region` makes 4 tets; the vertex is
/// classified on the tet's model region. Returns the new vertex.
std::optional<Entity> splitRegion(Mesh& mesh, Entity region, const Vec3& x,
                                  const ModifyOptions& options = {});

/// Edge swap (A.4). On a surface mesh: an edge with two triangles on one model face is
/// replaced by the other diagonal. In a volume mesh: the tets around the edge are replaced
/// by the best valid retriangulation of the ring polygon (2(n-2) tets inside a region; with
/// the boundary edge re-made between the two ring vertices on the model face for an edge
/// on a 2-manifold or non-manifold model face). Refused for edges on model edges or
/// vertices, when no configuration is valid, and (if requested) when none is better. Also
/// refused: rings with non-tet regions, a side of a model face with a single tet, and new
/// edges or faces that already exist elsewhere in the mesh.
bool swapEdge(Mesh& mesh, Entity edge, const ModifyOptions& options = {});

/// Edge collapse (A.5): removes vertex `remove` (one end of `edge`), merging it into the
/// other end. Refused unless rules 1-4 of A.5 hold and every changed element stays valid.
/// Rule 2a reads "removed on higher or equal order"; rule 3's face may be on the edge's
/// model entity or a higher-dimensional one; an entity merged into an existing one leaves
/// the survivor on the lower-order classification of the two (refused if equal orders
/// differ), so that a model edge or face stays discretised.
bool collapseEdge(Mesh& mesh, Entity edge, Entity remove, const ModifyOptions& options = {});

/// Vertex repositioning (A.6): moves `vertex` to `target` (with `targetParam` on its model
/// edge or face; `geometry` evaluates points there). If the move makes an element invalid,
/// bisects towards the current location in parameter space (handling periodic jumps as A.6
/// describes) up to options.maxBisections times. `geometry` may be null for vertices
/// classified in a region. Returns true if the vertex moved.
bool repositionVertex(Mesh& mesh, Entity vertex, const Vec3& target, const Vec2& targetParam,
                      const EntityGeometry* geometry, const ModifyOptions& options = {});

/// Cavity removal: destroys the tets `regions`, then the faces, edges and vertices
/// classified on a model region that no element uses any more (the inside of the cavity);
/// its boundary stays. The caller fills the cavity again (a reconnection, the star of a
/// new vertex).
void removeCavity(Mesh& mesh, std::span<const Entity> regions);

}  // namespace galm::mesh
