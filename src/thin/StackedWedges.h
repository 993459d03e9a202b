#pragma once
/// \file StackedWedges.h
/// Refinement through the thickness (thesis ch. 12, with 12.3.2's remeshing): the edges
/// of deficient paths are split (12.1: longest first, on the model entity of the edge,
/// refused if invalid), then every column between a boundary triangle and its opposite
/// face (a stack of wedges, Fig. 12.3) is deleted and rebuilt as N stacked wedges. The
/// diagonal directions of the lateral quads are chosen level by level so that no wedge is
/// cyclic (Rule 1): free quads start from the vertex-index order, and the invalid wedges
/// that quads constrained by the surrounding mesh force are propagated to another invalid
/// wedge or to a free boundary quad and flipped there (12.3.2, Fig. 12.11); a column with
/// every bounding side fixed is split at its centroids (Fig. 12.12b). Path vertices
/// are equidistributed along the line between the vertex and its opposite vertex, on
/// their model entity (13.2).

#include <map>
#include <string>
#include <vector>

#include "mesh/Mesh.h"
#include "model/Model.h"
#include "thin/OppositeVertices.h"

namespace galm::thin {

/// Options of the refinement.
struct StackOptions {
  int through = 4;  ///< N_t: edges wanted through the thickness
  /// Ratio of the last to the first element height along a path (1: equidistributed;
  /// > 1 clusters the nodes towards both walls symmetrically).
  double wallRatio = 1.0;
};

/// What the refinement did.
struct StackResult {
  int candidateColumns = 0;   ///< boundary triangles whose opposite face exists
  int rebuiltColumns = 0;     ///< columns rebuilt as stacked wedges
  int splitEdges = 0;         ///< edge splits made along deficient paths
  int refusedSplits = 0;      ///< splits refused (the new elements would be invalid)
  int flippedQuads = 0;       ///< quad directions flipped to make wedges valid (12.3.2)
  int waves = 0;              ///< fixed sides passed on through columns to a free boundary
  int matchingSplits = 0;     ///< wall edges split to match the opposite wall (V configuration)
  int starVertices = 0;       ///< star centres collapsed onto their quads (12.2.5; thicken)
  /// Columns with every bounding side fixed, split at the centroids of their base and top
  /// and rebuilt as three columns (Fig. 12.12b).
  int centroidSplits = 0;
  bool undone = false;        ///< the changes made the mesh worse and were undone (thicken)
  /// Columns left as split, by reason (constrained by the mesh around them, not a stack of
  /// wedges, unresolvable directions, invalid geometry).
  int constrainedColumns = 0, notWedgeColumns = 0, cyclicColumns = 0, invalidColumns = 0;
  /// Why the columns on a reference vertex were left as they are, by vertex index.
  std::map<int, std::string> columnReason;
};

/// Refines `mesh` through the thickness along the deficient paths of `search` (made on this
/// mesh), rebuilding every column it can; the mesh stays valid throughout.
StackResult refineThroughThickness(mesh::Mesh& mesh, const model::Model& model,
                                   const OppositeSearch& search, const StackOptions& options);

/// Levels along a path of `n` edges from 0 to 1 with ratio `wallRatio` between the middle
/// and the wall heights (1: uniform), symmetric about the middle.
std::vector<double> pathLevels(int n, double wallRatio);

}  // namespace galm::thin
