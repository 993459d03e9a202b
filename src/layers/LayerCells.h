#pragma once
/// \file LayerCells.h
/// The cells of a boundary layer column (thesis 7.7-7.9) in one form for prisms,
/// transitions and blends. A *curve triangle* is three growth curves (A, B, C) listed
/// counter-clockwise seen from the side the layers grow to: the curves of a mesh face use's
/// vertices (a prism stack), or curves of a blend (7.9), which may share a base vertex. Cell
/// l of the column stands between level l and level l + 1 of the three curves, where a curve
/// with fewer than l + 1 layers stays at its top node (it is *clamped*). Corners that are the
/// same node are merged; each remaining side quad is split by the diagonal from its smallest
/// node (the vertex-ID order: base vertices by index, then curve nodes by their base
/// vertex's index, curve and level), and the cell is the cone from its smallest node over
/// its boundary triangles. For a plain prism this is the vertex-ID rule of 7.3/7.7 with the
/// two templates of Fig. 7.8, and the diagonals of a stack are parallel; the curves of one
/// vertex (a blend's fan) are consecutive in the order, whatever their indices.
/// This gives, by one rule:
///
///  - prisms (three tets) where all three curves rise;
///  - the transition tets of 7.8: one clamped curve leaves a pyramid (two tets, Type II),
///    two clamped curves one tet (Type I), over any number of levels;
///  - simple fixed and variable edge blends (Fig. 7.12, 7.13): a blend strip between two
///    prism stacks is a band of curve triangles with two curves at one base vertex, whose
///    first cell degenerates to the prism / 5-vertex wedge of the thesis and whose higher
///    cells are the hexahedron halves and 6-vertex wedges;
///  - vertex blends: curve triangles with all three curves at one vertex (first cell one tet).
///
/// Quads are split from both sides the same way (the rule depends only on the quad's
/// nodes), and a quad that collapses to a triangle needs no diagonal, so neighbouring cells
/// always conform. The nodes are identified by NodeKey:
/// level 0 of every curve at a vertex is that vertex.

#include <array>
#include <compare>
#include <vector>

#include "common/Vec.h"
#include "layers/GrowthCurve.h"
#include "layers/PrismTemplates.h"

namespace galm::layers {

/// Identity of a layer node: {-1, base vertex index} for level 0 (shared by every curve of
/// the vertex), {curve, level} above it.
struct NodeKey {
  int curve = -1;  ///< curve index, -1 for a base vertex
  int level = 0;   ///< node level, or the base vertex index when curve is -1
  auto operator<=>(const NodeKey&) const = default;
};

/// The key of node `level` of curve `c`, clamped to the curve's top node.
NodeKey nodeKeyOf(const std::vector<GrowthCurve>& curves, int c, int level);

/// The point of node `level` of curve `c`, clamped like nodeKeyOf.
const Vec3& nodePointOf(const std::vector<GrowthCurve>& curves, int c, int level);

/// Number of cells of a column: the largest layer count of its three curves.
int cellCount(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle);

/// One tet of a cell: its corner keys and points (positively oriented when valid).
struct CellTet {
  std::array<NodeKey, 4> keys;  ///< corner identities
  std::array<Vec3, 4> points;   ///< corner points
};

/// The tets of cell `layer` of a column (none to three).
std::vector<CellTet> cellTets(const std::vector<GrowthCurve>& curves,
                              const std::array<int, 3>& triangle, int layer);

/// The corner keys of a cell's tets, as cellTets gives them, in a fixed buffer: for the
/// bulk build, which makes millions and needs no points.
struct CellTetKeys {
  std::array<std::array<NodeKey, 4>, 8> tets;  ///< corner identities, `count` of them used
  int count = 0;                               ///< number of tets (none to three)
};

/// The corner keys of the tets of cell `layer` of a column, in cellTets' order.
CellTetKeys cellTetKeys(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle, int layer);

/// True if every curve of the column rises in this cell and the three bases differ: an
/// ordinary boundary layer prism (the others are transitions or blends).
bool isFullPrism(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle,
                 int layer);

/// Validity of a cell (6.2.3): every tet positive by orient3d and its largest dihedral
/// angle below alpha; a cell without tets is valid.
PrismCheck checkCell(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle,
                     int layer, const PrismCheckOptions& options = {});

/// The top face of a column: the top nodes of its three curves, in the triangle's order.
/// `degenerate` when two of them are the same node (no face is left on top).
struct ColumnTop {
  std::array<NodeKey, 3> keys;  ///< the three top nodes
  bool degenerate = false;      ///< two keys coincide
};

/// The top of a column (see ColumnTop).
ColumnTop columnTop(const std::vector<GrowthCurve>& curves, const std::array<int, 3>& triangle);

}  // namespace galm::layers
