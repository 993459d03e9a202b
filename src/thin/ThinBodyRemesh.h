#pragma once
/// \file ThinBodyRemesh.h
/// Local remeshing of thin bodies (thesis 12.3.2, taken to a whole model region). Where a
/// region is thin everywhere (a shell, a formed plate: every face is a wall with an
/// opposite wall, or a narrow side strip between them), its isotropic mesh has walls
/// meshed independently, so that few wedges exist and local modifications cannot make the
/// walls match (13.1.2). Instead, the region is rebuilt: the vertices of one wall (the
/// reference side) are projected onto the opposite model faces, edges and vertices, every
/// reference triangle becomes a column of N stacked wedges (diagonals through the smallest
/// vertex id, which never makes a cyclic wedge), and the side strips are re-made as N
/// rows of triangles on their model faces. The plan is checked (every new tet positive)
/// before the mesh is touched.

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// What happened to one model region.
struct BodyRemesh {
  int region = -1;              ///< the model region
  bool remeshed = false;        ///< rebuilt as stacked wedges
  std::vector<int> reference;   ///< reference-side model faces
  std::vector<int> opposite;    ///< opposite-side model faces
  std::vector<int> sides;       ///< side strips
  int columns = 0;              ///< reference triangles, each a column of N wedges
  int imprintSplits = 0;        ///< reference edges split where opposite model edges cross
  std::string reason;           ///< why it was not remeshed (empty if it was)
  bool folded = false;          ///< the topology matched, but some columns stayed inverted
  int refilledTets = 0;         ///< tets of neighbouring regions made again on shared side strips
};

/// Finds the regions of `mesh` that are thin everywhere (from `search`, made on this mesh
/// with the same N) and rebuilds them with `through` elements through the thickness and
/// node levels `levels` (0 to 1 along each path). Other regions keep their tets, but for
/// those on a rebuilt body's side strips, which are made again (NeighbourSeam.h);
/// `searchAgain` then gives the search on the changed mesh, for the regions after it.
/// Regions in `layered` (with boundary-layer tets) keep every tet: they are not rebuilt,
/// refilled or split along seams, so a body that would change them is left as it was.
/// `scaleInvariant`: the refills run on TetGen's canonical copy (VolumeOptions).
std::vector<BodyRemesh> remeshThinBodies(mesh::Mesh& mesh, const model::Model& model,
                                         const OppositeSearch& search, int through,
                                         const std::vector<double>& levels,
                                         const std::function<OppositeSearch()>& searchAgain = {},
                                         const std::set<int>& layered = {}, bool scaleInvariant = false);

}  // namespace galm::thin
