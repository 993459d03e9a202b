#pragma once
/// \file ThinCut.h
/// Thin walls inside thick regions (thesis 12.3.2's local remeshing, issue 18). The rebuild
/// as stacked wedges (thin/ThinBodyRemesh.h) takes bodies that are thin everywhere; in a
/// casting a thin wall joins thick parts. The wall is made a body of its own: where its
/// two sides end at a thick part (a face of the region that is neither a thin wall nor
/// spans from one side to the other, like the flange under a web), the region is cut by
/// the ruled face between the edge where one side ends and the edge of the other side
/// facing it (model/Split.h). The zone's border is therefore the wall's own outline at the
/// thick part, straight across the thickness: the zone holds every vertex of the wall's
/// two faces, and the thick part, meshed isotropically, is stitched to the rebuilt wall
/// along the cut faces (thin/NeighbourSeam.h refills its tets there). The mesh made on
/// the cut model is then classified back on the model: the cut faces' triangles are
/// interior, the regions the cut made are the region they came from.

#include <string>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "model/Split.h"
#include "surface/SurfaceMesher.h"

namespace galm::driver {

/// Where a thin wall of a region meets a thick part: a model edge of one side of the wall
/// and the edge of the other side facing it across the thickness.
struct WallCut {
  int region = -1;        ///< the model region
  int face = -1;          ///< the wall face the edge bounds
  int edge = -1;          ///< the edge where it ends at the thick part
  int oppositeFace = -1;  ///< the face across the wall
  int oppositeEdge = -1;  ///< its edge facing `edge`, or -1 where the opposite face runs on
                          ///< past the wall's end: then
  std::vector<Vec3> oppositePoints;  ///< the image of `edge` on it (closest points)
};

/// Options of the search for cuts.
struct WallCutOptions {
  /// A face is a thin wall of a region if at least this share of its vertices have a
  /// deficient path (the body rebuild's rule).
  double thinShare = 0.5;
  /// The opposite edge must lie within this multiple of the wall's thickness (the median
  /// length of its deficient paths' ends) of every sample of the edge.
  double reach = 1.5;
  /// and have a length within this share of the edge's.
  double lengthTolerance = 0.3;
  /// Segments of the edge's image on the opposite face where no edge of it faces the edge.
  int imageSamples = 8;
};

/// The cuts that make the thin walls of `mesh`'s regions (a tet mesh on `model`) bodies of
/// their own, for `through` elements across the faces `faces` (empty: all); regions that
/// are thin everywhere need none. `notes` gets one line per thin wall that was left (why).
std::vector<WallCut> findWallCuts(const mesh::Mesh& mesh, const model::Model& model,
                                  const std::vector<int>& faces, int through,
                                  std::vector<std::string>& notes, const WallCutOptions& options = {});

/// The surface options of `model` for its cut model: per-face and per-edge sizes go to the
/// pieces, spatial sizes are asked of the face or edge a piece lies on; cut faces get none.
surface::SurfaceOptions surfaceOptionsOnCut(const surface::SurfaceOptions& options,
                                            const model::SplitModel& split);

/// Classifies `mesh`, made on `split.model`, back onto `model`: every entity onto the
/// original entity it lies in (triangles on cut faces become interior), with parameters
/// on that entity where its dimension changed.
void classifyBack(mesh::Mesh& mesh, const model::SplitModel& split, const model::Model& model);

}  // namespace galm::driver
