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
///  - the zone's border is where the stacks end. A face beside a thin wall (sharing one of
///    its model edges: a floor at a rib's root, a boss, the end of the block a web runs
///    into) grows the wall's layers too, so that the wall's layers meet layers there
///    instead of ending with Fig. 7.15's slope, one element short; every stack's heights
///    come from one thickness field over all the walls (slope 1 from each sample), so the
///    layers beside a thin wall are as thin as its own and grade back to the mesh size.
///    Those faces' own layers end one face further out (5.6, Fig. 7.15), where the heights
///    are the mesh size again; thin and thick parts are joined by the volume fill, which
///    meshes everything between the stacks' tops and the faces without layers;
///  - where the slab left to the fill is much thinner than the surface mesh (a thin wall
///    under a coarse size the user chose), the surface is meshed again finer there
///    (layers/FillSizing.h), and the report says so. So are the places the layers cannot
///    reach: narrow side strips joining a wall to the wall across (a rim, a web's end) are
///    meshed with a triangle per element through the wall, and so are the end sections of
///    walls that end on a wider face (the face's triangles there join the two walls along
///    the boundary, where no layer or fill element can come between them).

#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/Thresholds.h"
#include "layers/LayerGrowth.h"
#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/PathSplits.h"
#include "thin/Thicken.h"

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
  /// Largest dihedral angle of a valid layer cell in the pass that grows thin-wall layers
  /// (degrees): the thin sections' quality bound (99.9% of tets under 170 degrees, issue
  /// 18), where boundary layers alone allow 174 (6.2.3). A cell over it is repaired
  /// (smoothed, shrunk, pruned) like an inverted one.
  double maxDihedralDeg = kFillMaxDihedralDeg;
  /// Faces beside a thin wall (sharing a model edge with it, into the same region) grow its
  /// layers too, graded from its heights: its layers then meet layers at the junction
  /// instead of ending there.
  bool junctionLayers = true;
  /// Growth of the end sections' refined size with the distance from the wall's end (a size
  /// field s + grading * distance, as the fill's refinement beside the layers grades).
  double endGrading = 0.3;
  /// The same on the walls' faces next to their end sections (steeper: only the triangles
  /// at the corner need the end section's size).
  double endWallGrading = 1.0;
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
  /// Of those, the faces beside thin walls that grow their layers (junctionLayers).
  std::set<FaceUse> junctionUses;
  int deficient = 0;               ///< deficient paths on those faces
  /// Surface sizes for the side strips (model face -> size).
  std::map<int, double> stripSizes;
  /// Per thin wall use: where its vertices are and how far their opposite vertices lie.
  std::map<FaceUse, std::pair<std::vector<Vec3>, std::vector<double>>> thickness;
  /// End sections: where a thin wall ends on another face (a casting's web running into
  /// the flat end of the block, a rib's top), that face's triangles join a wall vertex to
  /// its opposite vertex with fewer than N edges along the face, and neither layers nor the
  /// fill can add elements along a boundary edge. Per such face: points along those paths
  /// and along the wall's edges on the face, each with the size it asks there (a triangle
  /// per element across the wall); the face is meshed finer around them.
  std::map<int, std::pair<std::vector<Vec3>, std::vector<double>>> endSections;
  /// The walls' faces -> the faces with end sections they end on: meshed finer there too,
  /// in a narrower band (ThinWallOptions::endWallGrading), so that the layers' prisms at the
  /// corner stand on triangles of like sizes.
  std::map<int, std::set<int>> endWalls;
  std::vector<std::string> notes;  ///< faces with deficient paths left out, and why
};

/// The thin walls of `mesh` (a tet mesh on `model`) for `through` elements across the faces
/// `faces` (empty: all), leaving out the faces of the regions in `exclude` (rebuilt whole).
/// In the regions `thin` (bodies that were rebuilt whole, thin everywhere) every face use
/// with an opposite vertex is a thin wall, deficient or not.
ThinWalls findThinWalls(const mesh::Mesh& mesh, const model::Model& model, const std::vector<int>& faces,
                        int through, const std::set<int>& exclude, const ThinWallOptions& options = {},
                        const std::set<int>& thin = {});

/// Why a deficient path is left after the thin-wall layers (`grows`: its face grows them):
/// its path runs along another face (an end section meshed too coarsely) or a model edge;
/// its vertex is on a model edge or vertex, where the layers of the faces meeting there are
/// lowered or end; or the layers on its face are lowered there (collisions with the layers
/// across, converging neighbours); or its face grows none. Where splits along the paths
/// left were made (`splits`), also why they left this one: a split of any of its path's
/// edges would make a tet over `boundDeg`, or the rounds ran out.
std::string thinWallReason(const thin::RemainingPath& path, bool grows, const thin::PathSplitStats& splits = {},
                           double boundDeg = kFillMaxDihedralDeg);

/// The layer stacks of the thin wall uses of `walls` (junction uses included): each use's
/// layers as thick as the local surface mesh size `faceSize[face]`, or as 1 / elements of
/// the thickness where that is less (the thickness at a point: the smallest of
/// t_i + |x - x_i| over the samples x_i, t_i of every wall use, so it never exceeds what a
/// sample nearby allows, and a face beside a thin wall grades from the wall's thickness).
/// The layer stage then fits each stack to its share of the gap along its growth
/// direction (attrib::LayerStack::gapShare).
layers::LayerSpecSource thinWallSpecs(const ThinWalls& walls, const std::vector<double>& faceSize);

}  // namespace galm::driver
