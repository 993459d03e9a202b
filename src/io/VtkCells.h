#pragma once
/// \file VtkCells.h
/// VTK's cell types and node orders for galm's topologies, shared by the writers that use
/// VTK's conventions (VTU, and SU2, whose native format takes VTK's type ids and orders).

#include "io/VtuWriter.h"
#include "mesh/Topology.h"

namespace galm::io {

// VTK cell types (vtkCellType.h).
inline constexpr int kVtkTriangle = 5;
inline constexpr int kVtkQuad = 9;
inline constexpr int kVtkTetra = 10;
inline constexpr int kVtkWedge = 13;
inline constexpr int kVtkPyramid = 14;

// galm local vertex -> VTK local vertex, per topology (VTK node k = galm node map[k]).
//
// Tet: identity. VTK's tetra is positive when det[x1-x0, x2-x0, x3-x0] > 0, as galm's.
// Pyramid: identity. vtkPyramid's base (0,1,2,3) has its right-hand normal toward the
//   apex 4, as galm's (galm lists the base face as (0,3,2,1), outward).
// Prism: kPrismToVtkWedge = (0,2,1,3,5,4). vtkWedge documents (0,1,2) as the face whose
//   right-hand normal points away from (3,4,5), and its face table {0,1,2},{3,5,4},
//   {0,3,4,1},... and its triangulation (first tet {0,2,1,3}) assume exactly that. galm's
//   (0,1,2) has its normal toward (3,4,5) (Topology.h lists the outward bottom face as
//   (0,2,1)), so each triangle's winding is reversed. With this map every face VTK derives
//   is outward and VTK's triangulated volume of a positive galm prism is positive.
//   (Verdict's own wedge, used unreordered by older vtkMeshQuality, follows the Exodus
//   order, i.e. galm's: there the sign of a wedge volume depends on the VTK version.)
inline constexpr int kTetToVtk[4] = {0, 1, 2, 3};
inline constexpr const int* kPrismToVtk = kPrismToVtkWedge.data();
inline constexpr int kPyramidToVtk[5] = {0, 1, 2, 3, 4};
inline constexpr int kTriangleToVtk[3] = {0, 1, 2};
inline constexpr int kQuadToVtk[4] = {0, 1, 2, 3};

/// One topology as VTK writes it: type id, and VTK node k = galm vertex order[k].
struct CellKind {
  mesh::Topo topo;
  int vtkType;
  const int* order;
  int nodes;
};

// Volume elements first, then the boundary faces, each in index order: the cell order is
// deterministic, so two runs on the same input write byte-identical files. Quads on model
// faces are written too, so that boundary-layer meshes show their whole boundary.
inline constexpr CellKind kVolumeKinds[] = {{mesh::Topo::Tet, kVtkTetra, kTetToVtk, 4},
                                     {mesh::Topo::Prism, kVtkWedge, kPrismToVtk, 6},
                                     {mesh::Topo::Pyramid, kVtkPyramid, kPyramidToVtk, 5}};
inline constexpr CellKind kFaceKinds[] = {{mesh::Topo::Triangle, kVtkTriangle, kTriangleToVtk, 3},
                                   {mesh::Topo::Quad, kVtkQuad, kQuadToVtk, 4}};

}  // namespace galm::io
