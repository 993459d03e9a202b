#pragma once
/// \file WallImprint.h
/// Imprinting the opposite wall's topology on the reference wall of a thin body. CAD
/// systems split the two walls of a formed plate into faces independently (a fillet on the
/// outside is two faces, on the inside three; seams fall in different places), so the
/// image of the reference wall's mesh would run across opposite model edges and miss
/// opposite model vertices. Before the body is rebuilt, every opposite model vertex gets a
/// reference vertex whose image it is, and every reference edge whose image would cross an
/// opposite model edge is split where it crosses (A.1). Splitting both crossed edges of a
/// triangle makes the edge between the two new vertices, so the crossings join into a chain
/// of reference edges whose images run along the opposite model edge.

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/ThinTopology.h"

namespace galm::thin {

/// A point on the model: where the image of a reference vertex lies.
struct Located {
  Vec3 point;                 ///< the point
  Vec2 param = Vec2::Zero();  ///< its parameters on `on` (u on an edge, (u, v) on a face)
  EntityId on;                ///< the model entity it lies on
};

/// The faces of a thin body, by role, and the queries on them.
struct BodyWalls {
  const ModelClosure* closure = nullptr;  ///< the model's face closures
  std::set<int> faces;                    ///< all faces bounding the body
  std::set<int> ref;                      ///< reference wall: its mesh is kept
  std::set<int> opp;                      ///< opposite wall: the image of the reference wall
  std::set<int> sides;                    ///< side strips between the walls
  std::map<int, std::set<int>> oppositesOfRef;  ///< opposite faces seen from each ref face
  double thickness = 0;                   ///< a robust largest wall distance

  /// True if model entity e lies on the closure of a reference face.
  bool onRef(EntityId e) const;
  /// True if model entity e lies on the closure of an opposite face.
  bool onOpp(EntityId e) const;
  /// The side strips whose closure holds e.
  std::set<int> sideFacesAt(EntityId e) const;
  /// Opposite faces to look for the image of a point of reference entity e on.
  std::set<int> candidatesFor(EntityId e) const;
  /// How far an image may lie from its reference point: 1.5 thicknesses, 3 along a side
  /// strip (walls that slope into the strip make it wider than they are apart).
  double reach(bool alongSideStrip) const { return (alongSideStrip ? 3.0 : 1.5) * thickness; }
};

/// The image each imprinted reference vertex must have: an opposite model vertex or edge.
using ForcedImages = std::map<mesh::Entity, EntityId>;
/// The image of a reference vertex (honouring ForcedImages), or nullopt.
using ImageOf = std::function<std::optional<Located>(mesh::Entity)>;

/// Gives every opposite model vertex that no reference corner maps onto (`taken`: opposite
/// vertex -> the reference corner that does) a reference vertex: an existing one if it is close, else one made by splitting
/// the nearest reference edge or triangle. `beforeChange` runs before the first change.
/// Returns an empty string, or why an opposite vertex could not be imprinted.
std::string imprintOppositeVertices(mesh::Mesh& mesh, const model::Model& model,
                                    const BodyWalls& walls, const std::map<int, mesh::Entity>& taken,
                                    ForcedImages& forced, const std::function<void()>& beforeChange);

/// Splits every reference edge whose endpoints' images (from `image`) have no opposite
/// face in common, or cross a seam, where its image crosses the opposite model edge; the
/// new vertex (or an end within a twentieth of the edge) gets that edge as its forced
/// image. A triangle left with all three images on one opposite edge gives one of them back
/// its own image. Returns the number of edges split.
int imprintOppositeEdges(mesh::Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                         const ImageOf& image, ForcedImages& forced,
                         const std::function<void()>& beforeChange);

/// True if the images a and b can be joined by one image edge: some opposite entity holds
/// both (see `common`) and they are not on the two sides of a seam.
bool joinable(const model::Model& model, const BodyWalls& walls, const Located& a, const Located& b);

/// The opposite entity of dimension `dim` (1 or 2) whose closure holds both a and b.
std::optional<EntityId> commonOpposite(const model::Model& model, const BodyWalls& walls,
                                       EntityId a, EntityId b, int dim);

}  // namespace galm::thin
