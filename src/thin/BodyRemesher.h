#pragma once
/// \file BodyRemesher.h
/// The state of remeshThinBodies (ThinBodyRemesh.h) for one model region, internal to
/// src/thin. Each step is defined in the file of its concept:
///   - ThinBodyFaces.cpp: the pairs of opposite walls, which faces are reference walls,
///     which opposite walls and which side strips;
///   - WallImages.cpp: the image of a reference vertex on the opposite wall (its model
///     face, edge or vertex), and the model entity its path runs on;
///   - ThinBodyPlan.cpp: the paths and columns of stacked wedges, untangled and checked
///     before the mesh is touched;
///   - ThinBodyCommit.cpp: the region's tets and side strips replaced by the plan's, with
///     the neighbours' tets on shared side strips made again (the stitch, NeighbourSeam.h).

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/NeighbourSeam.h"
#include "thin/OppositeVertices.h"
#include "thin/ThinBodyRemesh.h"
#include "thin/ThinTopology.h"
#include "thin/WallImprint.h"

namespace galm::thin {

/// The planned path from a reference vertex to its image.
struct BodyPath {
  std::vector<Located> points;  ///< levels 1..n (n: the image)
  EntityId on;                  ///< entity of levels 1..n-1 and of the path edges
  /// The mesh vertices of levels 1..n where the path keeps an edge's mesh (keepAcrossEdge);
  /// empty: new vertices are made.
  std::vector<mesh::Entity> existing;
};

/// The planned column of stacked wedges on one reference triangle.
struct BodyColumn {
  std::array<mesh::Entity, 3> base;  ///< ordered so that its normal points out of the body
  std::vector<std::array<std::array<int, 2>, 4>> tets;  ///< (corner, level), positive order
  EntityId top;                      ///< opposite face of the image triangle
};

/// Rebuilds one thin model region as stacked wedges between a reference wall and its
/// projection (remeshThinBodies).
class BodyRemesher {
 public:
  /// A rebuild of regions of `mesh` from `search` (made on this mesh) with n elements
  /// through and node levels `levels`; `otherSide` takes the side with fewer faces as the
  /// reference; `rebuilt` are the regions rebuilt before, `layered` those whose tets stay;
  /// `scaleInvariant`: the neighbours' refill on TetGen's canonical copy.
  BodyRemesher(mesh::Mesh& mesh, const model::Model& model, const OppositeSearch& search, int n,
               const std::vector<double>& levels, bool otherSide, const std::set<int>& rebuilt,
               const std::set<int>& layered, bool scaleInvariant = false);

  /// Plans and, if the plan holds, commits the rebuild of `region`; the mesh is as it was
  /// if it does not (the reason says why).
  BodyRemesh run(int region);

 private:
  using Entity = mesh::Entity;

  // ---- ThinBodyFaces.cpp -------------------------------------------------------------
  /// Which faces of the region are walls, which side strips (into `out`); the reason the
  /// region is not a thin body, or empty.
  std::string classifyFaces(int region, BodyRemesh& out);

  /// True if model entity e is on a reference wall.
  bool onRef(EntityId e) const { return walls_.onRef(e); }
  /// True if model entity e is on an opposite wall.
  bool onOpp(EntityId e) const { return walls_.onOpp(e); }
  /// The side strips at model entity e.
  std::set<int> sideFacesAt(EntityId e) const { return walls_.sideFacesAt(e); }

  // ---- WallImages.cpp ----------------------------------------------------------------
  /// The image of reference vertex v: the closest point on the opposite entities of the
  /// same kind (a wall face, a model edge between the same kinds of faces, a model
  /// vertex); where the two walls' topology differs (a corner on one wall only), the
  /// closest point on the next higher kind.
  std::optional<Located> image(Entity v) const;
  /// The image of an imprinted vertex: on the opposite vertex or edge it stands for.
  std::optional<Located> forcedImage(Entity v, EntityId on) const;
  /// The image of a vertex that no imprint forced.
  std::optional<Located> freeImage(Entity v) const;
  /// True if every opposite wall at model vertex `opp` is seen from a reference wall at
  /// model vertex `ref`: the corners face each other. (A corner where the reference wall's
  /// CAD faces are merely split, beside an opposite corner of three walls, does not.)
  bool facesCorner(EntityId ref, EntityId opp) const;
  /// The reference corner that opposite model vertex w is the image of: the nearest of the
  /// corners that face it (two CAD corners a millimetre apart may face one opposite corner;
  /// the other then maps onto an edge or a face), or -1.
  int cornerOwner(int w) const;
  /// The closest point to v on the opposite faces that its entity may see.
  std::optional<Located> faceImage(Entity v) const;
  /// The closest opposite model edge to x (within reach) for a point of ref entity `on`: a
  /// corner or an edge next to a side strip maps onto an edge next to one.
  std::optional<Located> nearestOppositeEdge(const Vec3& x, EntityId on) const;
  /// The opposite model edge that every mesh vertex of ref model edge e maps onto, or -1.
  int matchedEdge(int e) const;
  /// A point moved onto its model entity (a path vertex on a side strip or a model edge).
  Located project(Located l, std::optional<Vec2> guess) const;
  /// A parameter guess on opposite face g for the image of v: from its opposite vertex.
  std::optional<Vec2> guessOn(Entity v, int g) const;
  /// The model entity a path from reference entity a to opposite entity b runs on.
  EntityId pathEntity(EntityId a, EntityId b, int region) const;
  /// The entity of dimension `dim` that a and b have in common across the body.
  std::optional<EntityId> common(EntityId a, EntityId b, int dim) const;

  // ---- ThinBodyPlan.cpp --------------------------------------------------------------
  /// Where path vertex `level` (0: v itself) of reference vertex v will be.
  Vec3 pointAt(Entity v, int level) const;
  /// The path from reference vertex v to its image: levels 1..n-1 on the entity between.
  BodyPath makePath(Entity v, const Located& img, int region) const;
  /// A model edge across the thickness that a face outside the body bounds too (a face of
  /// a neighbouring region, or of the thick part the wall was cut out of, spanning both):
  /// its mesh stays, so that the other face keeps conforming. Edge splits (A.1, which split
  /// the faces and tets around it, the neighbour's included) give it n segments, and the
  /// path of the reference corner along it reuses its vertices.
  std::string keepAcrossEdge(int e, int foreign, const std::function<void()>& save);
  /// Untangling (where the images of a few triangles fold over, near CAD sliver faces).
  /// An imprinted vertex stands for an opposite model vertex or edge, but the imprint may
  /// have reused a vertex up to a fifth of an edge away from where that entity projects: its
  /// column leans, and beside a sliver triangle it folds. Such a vertex moves on its
  /// reference entity under its image (halving the move until the reference triangles
  /// around it keep their orientation). Every other image in `tangled` that is not an
  /// opposite corner moves to the closest point on its entity to the mean of its wall
  /// neighbours' images.
  void untangle(const std::set<Entity>& tangled, int region);
  /// Moves reference vertex v (on a reference face or model edge) towards the point of its
  /// entity closest to `under`, to the first of the whole, half, ... of the way that leaves
  /// fewer inverted tets in its columns and the reference triangles around it unflipped;
  /// else it stays. The old tets are not kept valid: they are deleted by the commit, and a
  /// plan that fails restores the saved mesh.
  void straighten(Entity v, const Vec3& under, int region);
  /// Tets in the regions with boundary layers.
  int layeredTets() const;
  /// The whole plan of `region` (walls, images, imprint, paths, columns); the reason it
  /// failed, or empty. Its steps follow; each returns the reason it failed, or empty.
  std::string plan(int region, BodyRemesh& out);
  /// Keeps a copy of the mesh before the first change (a failed plan restores it).
  void saveMesh();
  /// The opposite wall's vertices and edges that the reference wall lacks, imprinted on it,
  /// and the seams with other regions matched; fails if that would split layer tets.
  std::string imprintOppositeWall(int region);
  /// The path of every reference vertex to its image (paths_); an opposite corner hit by
  /// a reference corner goes into oppVertexHit.
  std::string pathsOfReferenceVertices(int region, std::map<int, Entity>& oppVertexHit);
  /// An opposite corner with no reference corner (the walls' topology differs there): the
  /// reference vertex whose image is closest takes it, if it is close.
  std::string takeOppositeCorners(int region, std::map<int, Entity>& oppVertexHit);
  /// The image of every reference edge classified (imageEdgeOn_), covering every opposite
  /// model edge.
  std::string classifyEdgeImages();
  /// Everything deleted belongs to this body alone, but for the seams and the refilled
  /// side strips (keepAcrossEdge).
  std::string checkDeletedEdges(int region);
  /// The columns, their images untangled where a few fold over (up to 8 rounds).
  std::string planUntangledColumns(int region, BodyRemesh& out);
  /// The columns of stacked wedges; the corners of columns with an inverted tet go into
  /// `tangled` (their count and first place into inverted_, invertedAt_).
  std::string planColumns(std::set<Entity>& tangled);
  /// The column on reference triangle f: its base (ordered so that its normal points out of
  /// the body, decided once, from the old tet on it) and the tets of its sweep; tets that
  /// would be inverted are left out and counted in `inverted` (the first one's place goes
  /// to invertedAt_).
  BodyColumn columnOn(Entity f, int& inverted);
  /// The one tet of the region on reference triangle f (a face shared with another region
  /// has one on each side), or an invalid handle.
  Entity tetOn(Entity f) const;
  /// Tets that would be inverted in the columns on the reference triangles around v.
  int invertedAround(Entity v);
  /// The reference triangles around reference vertex v.
  std::vector<Entity> refTrianglesAround(Entity v) const;

  // ---- ThinBodyCommit.cpp ------------------------------------------------------------
  /// Replaces the region's tets and side strips by the plan's; returns the number of the
  /// neighbours' tets made again.
  int commit(int region);

  mesh::Mesh& mesh_;
  const model::Model& model_;
  const OppositeSearch& search_;
  int n_;
  const std::vector<double>& levels_;
  ModelClosure closure_;
  bool otherSide_;                ///< the reference side is the one with fewer faces
  const std::set<int>& rebuilt_;  ///< regions rebuilt before this one
  const std::set<int>& layered_;  ///< regions with boundary layers (every tet stays)
  bool scaleInvariant_;            ///< the neighbours' refill on TetGen's canonical copy
  std::set<int> refill_;          ///< side strips shared with a neighbour, whose tets are made again
  ReusedImages reused_;           ///< reference vertex -> the existing seam vertex that is its image
  int region_ = -1;               ///< the region being rebuilt
  std::map<int, std::vector<int>> entriesOf_;  ///< face -> search entries looking into the region
  std::set<int> thin_;            ///< faces most of whose vertices have a deficient path
  BodyWalls walls_;
  ForcedImages forced_;
  mutable std::map<int, int> matched_;  ///< ref model edge -> the opposite edge it maps onto
  mutable std::map<int, int> owner_;    ///< opposite model vertex -> its reference corner
  int imprinted_ = 0;                   ///< imprinted reference vertices
  mutable std::map<Entity, std::pair<EntityId, std::optional<Located>>> images_;  ///< cache of image()
  std::optional<mesh::Mesh> saved_;     ///< the mesh before the first imprint split
  mutable double lastImageDistance_ = 0;
  std::map<Entity, BodyPath> paths_;    ///< reference vertex -> its path
  std::map<Entity, Entity> oppositeOf_;  ///< reference vertex -> its opposite vertex
  std::map<Entity, EntityId> imageEdgeOn_;  ///< reference edge -> model entity of its image
  std::vector<BodyColumn> columns_;
  std::map<Entity, std::array<Entity, 3>> baseOf_;  ///< reference triangle -> its ordered base
  int inverted_ = 0;                ///< tets of the last planColumns that would be inverted
  Vec3 invertedAt_ = Vec3::Zero();  ///< where the first of them is
};

}  // namespace galm::thin
