#pragma once
/// \file ThinWallLayers.h
/// Thin walls inside thick regions, grown as layers (issue 18). Where a region is thin
/// everywhere, the body rebuild (thin/ThinBodyRemesh.h) makes it N stacked wedges between
/// its walls. A casting is thin and thick in one solid: its thin walls end at bosses,
/// fillets and floors in the middle of model faces, where neither a model edge nor a cut
/// closes the thin part off, and the isotropic mesh's tets there are no stacks of wedges
/// (the column method leaves them "not wedges" or "constrained").
///
/// The thesis' future work (ch. 15) asks for "the direct creation of layers of prisms
/// between matching sets of mesh faces on opposite model faces", and ch. 10 weighs the
/// advancing layers method for it: the layers of opposite walls would interfere, and
/// resolving that (ch. 8) would be costly. galm's layer stage limits every stack to its
/// share of the gap *before* it grows (LayerProximity.h), so the layers never interfere,
/// and it already meets faces without layers, corners and junctions (ch. 5-7). So:
///
///  - **detection** is the thesis' (ch. 11): the isotropic mesh's deficient paths. A face
///    use is a thin wall where at least `thinShare` of its vertices with an opposite
///    vertex have a deficient path;
///  - where the wall across is a thin wall use too, each grows L = ceil((N - 1) / 2)
///    layers whose stack fills L / (2L + 1) of the gap to it (attrib::LayerStack::gapShare),
///    and the fill keeps the middle share, one element through it, so that 2L + 1 >= N
///    elements lie on every path across; where it is not (a face of another region, one
///    left out), the wall grows N - 1 layers filling (N - 1) / N of the gap. Where the wall
///    is thick the layers stay at the local mesh size (aspect 1 prisms, what the isotropic
///    mesh would have);
///  - the zone's border is where the stacks end: at the edge of a thin wall's model face
///    the layers run on along the face beyond (5.6's boundary curves), or end with the
///    slope of Fig. 7.15; thin and thick parts are joined by the volume fill, which meshes
///    everything between the stacks' tops and the faces without layers;
///  - where the slab left to the fill is much thinner than the surface mesh (a thin wall
///    under a coarse size the user chose), the surface is meshed again finer there
///    (layers/FillSizing.h), and the report says so.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "layers/LayerGrowth.h"
#include "mesh/Mesh.h"
#include "model/Model.h"

namespace galm::driver {

/// Options of the thin-wall detection.
struct ThinWallOptions {
  /// A face use is a thin wall if more than this share of its vertices that have an
  /// opposite vertex have a deficient path. 0 (the default): any deficient path. A face
  /// that is thin in part then grows layers all over (aspect 1 prisms where it is thick,
  /// which cost no more than tets); a face left out would be a junction where the layers
  /// of its thin neighbours end (Fig. 7.15), with fewer elements across there.
  double thinShare = 0;
  /// Side strips of a thin wall (a narrow face that joins a thin wall use to the wall
  /// opposite it: a web's end, a rim, the top of a short ring, itself a thin wall the
  /// other way) are meshed with this many triangles per element through the wall, so that
  /// the layers of both walls run on along the strip (5.6) and the fill between them has
  /// triangles as wide as it is.
  double stripTrianglesPerElement = 1.0;
  /// A face is narrow if it is at most this many wall thicknesses wide (width: twice its
  /// area over its perimeter; the body rebuild's rule for side strips).
  double stripWidth = 1.5;
  /// A side strip that is a thin wall itself, in a body thin in two directions, is meshed
  /// finer only where fewer than this many of its triangles span its width (its own layers
  /// need room to meet the walls').
  double wallStripTriangles = 2.0;
  /// Layers each wall grows beyond what N needs, so that where the layer stage lowers or
  /// ends one wall's stack (junctions, collisions, converging corners) the other wall's and
  /// the fill still give N. 0 by default: every spare layer costs a layer of prisms over
  /// every thin wall, and thins the fill's slab (which the surface may then need refined
  /// for); with 1, N = 4 gets 7 through, past the N + 1 edges the thesis' search walks.
  int spareLayers = 0;
};

/// The layers of one thin wall use.
struct ThinWallStack {
  int layers = 0;    ///< layers it grows
  int elements = 0;  ///< elements across the wall it plans for (its layers' share: layers / elements)
};

/// The stack for `through` elements across a wall that grows layers from both sides
/// (`bothWalls`: L = ceil((N - 1) / 2) each, 2L + 1 elements) or from this one (N - 1),
/// with `spare` more layers on each wall.
ThinWallStack stackFor(int through, bool bothWalls, int spare = 0);

/// The thin walls found on a tet mesh.
struct ThinWalls {
  std::map<FaceUse, ThinWallStack> stacks;  ///< face uses that grow thin-wall layers
  int deficient = 0;               ///< deficient paths on those faces
  /// Surface sizes for the side strips (model face -> size).
  std::map<int, double> stripSizes;
  /// Per thin wall use: where its vertices are and how far their opposite vertices lie.
  std::map<FaceUse, std::pair<std::vector<Vec3>, std::vector<double>>> thickness;
  std::vector<std::string> notes;  ///< faces with deficient paths left out, and why
};

/// The thin walls of `mesh` (a tet mesh on `model`) for `through` elements across the faces
/// `faces` (empty: all), leaving out the faces of the regions in `exclude` (rebuilt whole).
/// In the regions `thin` (bodies that were rebuilt whole, thin everywhere) every face use
/// with an opposite vertex is a thin wall, deficient or not.
ThinWalls findThinWalls(const mesh::Mesh& mesh, const model::Model& model, const std::vector<int>& faces,
                        int through, const std::set<int>& exclude, const ThinWallOptions& options = {},
                        const std::set<int>& thin = {});

/// The layer stacks of the thin wall uses of `walls`: each use's layers as thick as the
/// local surface mesh size `faceSize[face]`, or as 1 / elements of the wall's thickness
/// where that is less (the thickness at a point: the smallest of t_i + |x - x_i| over the
/// samples x_i, t_i of its use, so it never exceeds what a sample nearby allows). The
/// layer stage then fits each stack to its share of the gap along its growth direction
/// (attrib::LayerStack::gapShare).
layers::LayerSpecSource thinWallSpecs(const ThinWalls& walls, const std::vector<double>& faceSize);

}  // namespace galm::driver
