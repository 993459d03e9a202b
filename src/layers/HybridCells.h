#pragma once
/// \file HybridCells.h
/// Hybrid layers (`galm mesh --elements hybrid`): the boundary layer prisms, which the layer
/// stage builds as three tets each (7.7) so that TetGen can fill the rest, merged back into
/// prism cells after the fill, with pyramids where a prism's side quad faces tets.
///
/// The thesis lists prisms as future work (ch. 15); cell-centred CFD solvers want them (a
/// split prism triples the cells of the layers). The rule for each side quad of a prism,
/// whose two triangles the mesh has:
///  - both triangles on one model face: the quad is a boundary quad on that face (a layer
///    running onto a face without layers, 7.6);
///  - both triangles shared with the tets of one other merged prism: a quad between prisms;
///  - both triangles shared with two tets that are no prism's and have the same fourth
///    vertex (the fill's tets at a layer top that ends, a transition, a blend): those two
///    tets become a pyramid on the quad;
///  - two such tets with different apexes (or no positive pyramid on their apex): the tets
///    around the quad's diagonal on that side, all no prism's, are replaced by a pyramid on
///    the quad with a new vertex as its apex and tets from that vertex to the shell's outer
///    triangles, if every new cell is positive (the vertex is tried at a few heights above
///    the quad, the one with the smallest worst dihedral kept);
///  - one triangle on another prism's tet and the other on a tet that is no prism's (two
///    blends' prisms sharing a triangle where a vertex has one growth curve): a shell
///    pyramid as above, taking that prism's tets too; of the two, the lower index keeps its
///    prism and the other stays split;
///  - anything else: the prism stays three tets.
/// A layer prism that stays split (not valid) meets its merged neighbours with quads too,
/// so that one bad prism does not split the whole layer around it: with one merged
/// neighbour, the two of its tets on that quad (which share their apex) become a pyramid;
/// with two or three, a vertex at its centroid makes a pyramid on each of their quads and
/// tets on its other triangles (where the centroid does not see every face, the deepest point
/// of the kernel, StarKernel.h). A split prism whose tets a shell takes makes one star of
/// its tets and the shell's, with a pyramid on each of those quads. Where no such vertex
/// exists, each merged neighbour's quad gets a shell pyramid from its tets instead, as long
/// as the shells do not overlap. Round after round, a prism that cannot merge is taken out
/// (and the merged neighbours of a split prism none of whose plans is positive), until
/// every merged prism's quads hold; each fill tet joins at most one pyramid (the first
/// prism in index order takes it).
/// Validity is Pointwise's rule: a prism merges only if all six of its decompositions into
/// three tets are positive (exact orient3d), a pyramid only if both of its decompositions are;
/// a cell that fails stays tets. The mesh stays conforming: every quad is shared by two
/// cells with quad faces there, is a pyramid's base, or lies on a model face.

#include <array>
#include <vector>

#include "layers/LayerGrowth.h"
#include "mesh/Mesh.h"

namespace galm::layers {

/// A boundary layer prism by its six vertices, in Topology.h's prism order: 0 1 2 the
/// bottom (node l of three growth curves, counter-clockwise seen from the layers), 3 4 5 the
/// top (node l + 1 of the same curves); LayerResult::prismCells lists them.
using LayerPrism = std::array<mesh::Entity, 6>;

/// What hybridize() made.
struct HybridStats {
  int prisms = 0;          ///< layer prisms merged into prism cells
  int pyramids = 0;        ///< pyramids on prisms' side quads
  /// Layer prisms left split with merged prisms on two or three sides: a vertex at the
  /// centroid, a pyramid on each of those quads, tets on the other triangles.
  int centroidSplits = 0;
  int boundaryQuads = 0;   ///< quads on model faces (prisms' side quads there)
  /// Pyramids on quads whose two tets across had different apexes: a vertex in the shell of
  /// the quad's diagonal, joined to the shell's outer triangles by tets.
  int shellPyramids = 0;
  int splitPrisms = 0;     ///< layer prisms left as tets (total of the three below)
  int invalidPrisms = 0;   ///< ... because a decomposition was not positive
  int changedPrisms = 0;   ///< ... because their three tets are no longer in the mesh
  int unmatchedPrisms = 0; ///< ... because a side quad faced neither a quad nor a pyramid's base
  int tets = 0;            ///< tets left in the mesh
};

/// Merges the prisms of `prisms` in `mesh` (a valid tet mesh) into prism cells, with
/// pyramids on their side quads where the rule above allows. `layerOfPrism` gets each prism
/// cell's layer index, by prism index; `layerOfTet` (by tet index, -1 for the fill's) is
/// kept up to date: the tets taken out get -1, a split prism's new tets its layer, a shell's
/// new tets the layer of the tet each replaces.
HybridStats hybridize(mesh::Mesh& mesh, const std::vector<std::pair<LayerPrism, int>>& prisms,
                      std::vector<int>& layerOfPrism, std::vector<int>& layerOfTet);

/// True if all six decompositions of the prism with corners p (Topology.h's order) into
/// three tets are positive.
bool prismDecompositionsPositive(const std::array<Vec3, 6>& p);

/// True if both decompositions of the pyramid with base p[0..3] and apex p[4] into two tets
/// are positive.
bool pyramidDecompositionsPositive(const std::array<Vec3, 5>& p);

}  // namespace galm::layers
