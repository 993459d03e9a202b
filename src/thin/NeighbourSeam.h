#pragma once
/// \file NeighbourSeam.h
/// Where a rebuilt thin body meets another region. The rebuild re-makes the opposite wall
/// and the side strips; a neighbouring region whose faces end on those walls' model edges,
/// or whose tets stand on a side strip (a duct's end on the body it leaves, a rib's foot),
/// must stay conforming. Two things keep it so:
///  - the seam: every opposite model edge (and vertex) that a face outside the body also
///    bounds keeps its mesh vertices. The reference and opposite discretisations of such an
///    edge are made to match one to one, by edge splits (A.1) on either side, so that every
///    vertex there is the image of exactly one reference vertex;
///  - the refill: the neighbour's tets on a re-made side strip are removed before the
///    rebuild, and TetGen fills the space between the strip's new triangles and the
///    neighbour's remaining mesh again.

#include <array>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/ThinTopology.h"
#include "thin/WallImprint.h"

namespace galm::thin {

/// Reference vertices whose image is an existing mesh vertex (on a seam), kept as it is.
using ReusedImages = std::map<mesh::Entity, mesh::Entity>;

/// A face outside the body that bounds model entity e, or -1.
int foreignFaceAt(const BodyWalls& walls, EntityId e);

/// Makes the seams match: for every opposite model edge that a face outside the body bounds,
/// pairs its mesh vertices with the reference vertices whose images (from `image`) lie on
/// it (within a third of the local spacing), splits reference edges under the vertices
/// left over and opposite edges at the images left over, and records every pair in
/// `reused`; opposite model vertices on seams are paired with the reference corner that
/// maps onto them. `beforeChange` runs before the first split. Returns an empty string, or
/// why a seam could not be matched.
std::string matchSeams(mesh::Mesh& mesh, const model::Model& model, const BodyWalls& walls,
                       const ImageOf& image, ReusedImages& reused,
                       const std::function<void()>& beforeChange);

/// The part of neighbouring regions removed from around re-made faces, to be filled again.
struct NeighbourCavity {
  /// A face bounding the hole: its vertices, and whether the hole lies on its normal's side.
  struct Face {
    std::array<mesh::Entity, 3> vertices;  ///< in the face's stored order
    bool holeAbove = false;                ///< the removed tets were on the normal's side
    int region = -1;                       ///< the region of the removed tets
  };
  std::vector<Face> faces;          ///< the hole's faces that stay (not on a re-made face)
  std::map<int, int> regionBeyond;  ///< re-made face -> the neighbour region on its other side
  int removedTets = 0;              ///< tets removed
};

/// Removes the tets of regions other than `body` that touch the closure of a face in
/// `remade` (which the rebuild of `body` re-makes) by a vertex, and records the faces that
/// stay around the hole.
NeighbourCavity openNeighbours(mesh::Mesh& mesh, const ModelClosure& closure,
                               const std::set<int>& remade, int body);

/// Fills the hole of `cavity` again with TetGen, between the faces that stayed and the new
/// triangles on the re-made faces (classified on them, with the rebuilt body's tet on their
/// other side). Throws Error(Meshing) if TetGen cannot. `scaleInvariant`: TetGen fills the
/// hole's canonical copy (volume::VolumeOptions::scaleInvariant).
void refillNeighbours(mesh::Mesh& mesh, const NeighbourCavity& cavity, int body, bool scaleInvariant = false);

}  // namespace galm::thin
