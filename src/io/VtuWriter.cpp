#include "io/VtuWriter.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <vector>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "mesh/Topology.h"

namespace galm::io {

namespace {

using mesh::Entity;
using mesh::Topo;

// VTK cell types (vtkCellType.h).
constexpr int kVtkTriangle = 5;
constexpr int kVtkQuad = 9;
constexpr int kVtkTetra = 10;
constexpr int kVtkWedge = 13;
constexpr int kVtkPyramid = 14;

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
constexpr int kTetToVtk[4] = {0, 1, 2, 3};
constexpr const int* kPrismToVtk = kPrismToVtkWedge.data();
constexpr int kPyramidToVtk[5] = {0, 1, 2, 3, 4};
constexpr int kTriangleToVtk[3] = {0, 1, 2};
constexpr int kQuadToVtk[4] = {0, 1, 2, 3};

struct CellKind {
  Topo topo;
  int vtkType;
  const int* order;
  int nodes;
};

// Volume elements first, then the boundary faces, each in index order: the cell order is
// deterministic, so two runs on the same input write byte-identical files. Quads on model
// faces are written too, so that boundary-layer meshes show their whole boundary.
constexpr CellKind kVolumeKinds[] = {{Topo::Tet, kVtkTetra, kTetToVtk, 4},
                                     {Topo::Prism, kVtkWedge, kPrismToVtk, 6},
                                     {Topo::Pyramid, kVtkPyramid, kPyramidToVtk, 5}};
constexpr CellKind kFaceKinds[] = {{Topo::Triangle, kVtkTriangle, kTriangleToVtk, 3},
                                   {Topo::Quad, kVtkQuad, kQuadToVtk, 4}};

struct Cell {
  Entity e;
  const CellKind* kind;
};

}  // namespace

void writeVtu(const mesh::Mesh& m, const std::string& path, const std::vector<int>& layerOfTet) {
  // Throws Error(Input) naming the path when the folder is missing or read-only.
  AtomicFile file(path);

  // Compact point numbering over live vertices, in index order (deleted slots are skipped).
  const int vertexSlots = m.capacity(Topo::Vertex);
  std::vector<int64_t> pointId(vertexSlots, -1);
  int64_t points = 0;
  for (int32_t i = 0; i < vertexSlots; ++i)
    if (m.alive(Entity{Topo::Vertex, i})) pointId[i] = points++;

  std::vector<Cell> cells;
  for (const CellKind& k : kVolumeKinds) {
    const int n = m.capacity(k.topo);
    for (int32_t i = 0; i < n; ++i)
      if (m.alive(Entity{k.topo, i})) cells.push_back({Entity{k.topo, i}, &k});
  }
  for (const CellKind& k : kFaceKinds) {
    const int n = m.capacity(k.topo);
    for (int32_t i = 0; i < n; ++i) {
      const Entity e{k.topo, i};
      if (m.alive(e) && m.classification(e).dim == 2) cells.push_back({e, &k});
    }
  }

  std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
  if (!out) throwInput(path + ": cannot open '" + file.tempPath() + "' for writing");
  out << std::setprecision(17);

  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells.size()
      << "\">\n";

  out << "      <Points>\n"
         "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int32_t i = 0; i < vertexSlots; ++i) {
    if (pointId[i] < 0) continue;
    const Vec3& x = m.point(Entity{Topo::Vertex, i});
    out << "          " << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  }
  out << "        </DataArray>\n"
         "      </Points>\n";

  out << "      <Cells>\n"
         "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Cell& c : cells) {
    const mesh::EntityList v = m.vertices(c.e);
    out << "         ";
    for (int k = 0; k < c.kind->nodes; ++k) out << ' ' << pointId[v[c.kind->order[k]].index];
    out << '\n';
  }
  out << "        </DataArray>\n"
         "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  int64_t offset = 0;
  for (size_t i = 0; i < cells.size(); ++i) {
    offset += cells[i].kind->nodes;
    out << (i % 16 == 0 ? "          " : " ") << offset << (i % 16 == 15 ? "\n" : "");
  }
  if (cells.size() % 16 != 0) out << '\n';
  out << "        </DataArray>\n"
         "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t i = 0; i < cells.size(); ++i)
    out << (i % 16 == 0 ? "          " : " ") << cells[i].kind->vtkType
        << (i % 16 == 15 ? "\n" : "");
  if (cells.size() % 16 != 0) out << '\n';
  out << "        </DataArray>\n"
         "      </Cells>\n";

  // Cell data: the model entity each cell lies in, for thresholding and colouring in
  // ParaView. "dim" is the element's dimension (3 for volume elements, 2 for faces).
  auto intArray = [&](const char* name, auto value) {
    out << "        <DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < cells.size(); ++i)
      out << (i % 16 == 0 ? "          " : " ") << value(cells[i])
          << (i % 16 == 15 ? "\n" : "");
    if (cells.size() % 16 != 0) out << '\n';
    out << "        </DataArray>\n";
  };
  out << "      <CellData Scalars=\"region\">\n";
  intArray("region", [&](const Cell& c) {
    const EntityId on = m.classification(c.e);
    return c.e.dim() == 3 && on.dim == 3 ? on.tag : -1;
  });
  intArray("face", [&](const Cell& c) {
    const EntityId on = m.classification(c.e);
    return c.e.dim() == 2 && on.dim == 2 ? on.tag : -1;
  });
  intArray("dim", [&](const Cell& c) { return c.e.dim(); });
  if (!layerOfTet.empty())
    intArray("layer", [&](const Cell& c) {
      return c.e.topo == Topo::Tet && size_t(c.e.index) < layerOfTet.size() ? layerOfTet[c.e.index]
                                                                              : -1;
    });
  out << "      </CellData>\n"
         "    </Piece>\n"
         "  </UnstructuredGrid>\n"
         "</VTKFile>\n";

  out.flush();
  out.close();
  if (!out) throwInput(path + ": write failed (disk full or I/O error)");
  file.commit();
}

}  // namespace galm::io
