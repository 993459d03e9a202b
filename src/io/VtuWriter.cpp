#include "io/VtuWriter.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <vector>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "io/VtkCells.h"
#include "mesh/Topology.h"

namespace galm::io {

namespace {

using mesh::Entity;
using mesh::Topo;

using io::kVolumeKinds;
using io::kFaceKinds;
using io::CellKind;

struct Cell {
  Entity e;
  const CellKind* kind;
};

}  // namespace

void writeVtu(const mesh::Mesh& m, const std::string& path, const std::vector<int>& layerOfTet,
              const std::vector<int>& layerOfPrism) {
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
  if (!layerOfTet.empty() || !layerOfPrism.empty())
    intArray("layer", [&](const Cell& c) {
      const std::vector<int>& of = c.e.topo == Topo::Prism ? layerOfPrism : layerOfTet;
      return (c.e.topo == Topo::Tet || c.e.topo == Topo::Prism) && size_t(c.e.index) < of.size() ? of[c.e.index]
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
