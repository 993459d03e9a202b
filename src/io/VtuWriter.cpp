#include "io/VtuWriter.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <fstream>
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

// One DataArray's values: text (numbers separated by spaces, exact) or raw bytes in the
// machine's byte order (little-endian on every machine galm builds for; the header says so).
struct DataArray {
  std::string name;  // empty for the points
  const char* type;  // VTK's type name
  int components;
  bool binary;
  std::string data;

  template <class T>
  void put(T v) {
    if (binary) {
      char bytes[sizeof(T)];
      std::memcpy(bytes, &v, sizeof(T));
      data.append(bytes, sizeof(T));
      return;
    }
    char buf[32];
    if (!data.empty()) data.push_back(' ');
    if constexpr (std::is_same_v<T, uint8_t>) data.append(buf, std::to_chars(buf, buf + sizeof buf, int(v)).ptr);
    else data.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);  // shortest exact form
  }
};

}  // namespace

void writeVtu(const mesh::Mesh& m, const std::string& path, const std::vector<int>& layerOfTet,
              const std::vector<int>& layerOfPrism, VtuEncoding encoding) {
  static_assert(std::endian::native == std::endian::little, "VTU files say LittleEndian");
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

  // The arrays, in file order: each one's values, as text or as raw little-endian bytes.
  const bool binary = encoding == VtuEncoding::Binary;
  std::vector<DataArray> arrays;
  auto add = [&](DataArray a) { arrays.push_back(std::move(a)); };
  {
    DataArray xyz{"", "Float64", 3, binary, {}};
    for (int32_t i = 0; i < vertexSlots; ++i)
      if (pointId[i] >= 0)
        for (int k = 0; k < 3; ++k) xyz.put(m.point(Entity{Topo::Vertex, i})[k]);
    add(std::move(xyz));
  }
  {
    DataArray connectivity{"connectivity", "Int64", 1, binary, {}}, offsets{"offsets", "Int64", 1, binary, {}},
        types{"types", "UInt8", 1, binary, {}};
    int64_t offset = 0;
    for (const Cell& c : cells) {
      const mesh::EntityList v = m.vertices(c.e);
      for (int k = 0; k < c.kind->nodes; ++k) connectivity.put(pointId[v[c.kind->order[k]].index]);
      offsets.put(offset += c.kind->nodes);
      types.put(uint8_t(c.kind->vtkType));
    }
    add(std::move(connectivity));
    add(std::move(offsets));
    add(std::move(types));
  }
  // Cell data: the model entity each cell lies in, for thresholding and colouring in
  // ParaView. "dim" is the element's dimension (3 for volume elements, 2 for faces).
  auto intArray = [&](const char* name, auto value) {
    DataArray a{name, "Int32", 1, binary, {}};
    for (const Cell& c : cells) a.put(int32_t(value(c)));
    add(std::move(a));
  };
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

  std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
  if (!out) throwInput(path + ": cannot open '" + file.tempPath() + "' for writing");
  // Appended arrays: each one's offset into the appended block, which holds per array a
  // UInt64 byte count and the bytes.
  uint64_t appendedOffset = 0;
  auto writeArray = [&](const DataArray& a) {
    out << "        <DataArray type=\"" << a.type << "\"";
    if (!a.name.empty()) out << " Name=\"" << a.name << "\"";
    if (a.components != 1) out << " NumberOfComponents=\"" << a.components << "\"";
    if (binary) {
      out << " format=\"appended\" offset=\"" << appendedOffset << "\"/>\n";
      appendedOffset += sizeof(uint64_t) + a.data.size();
    } else {
      out << " format=\"ascii\">\n" << a.data << "\n        </DataArray>\n";
    }
  };
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\""
      << (binary ? " header_type=\"UInt64\"" : "") << ">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells.size() << "\">\n";
  out << "      <Points>\n";
  writeArray(arrays[0]);
  out << "      </Points>\n      <Cells>\n";
  for (int i = 1; i <= 3; ++i) writeArray(arrays[i]);
  out << "      </Cells>\n      <CellData Scalars=\"region\">\n";
  for (size_t i = 4; i < arrays.size(); ++i) writeArray(arrays[i]);
  out << "      </CellData>\n"
         "    </Piece>\n"
         "  </UnstructuredGrid>\n";
  if (binary) {
    out << "  <AppendedData encoding=\"raw\">\n_";
    for (const DataArray& a : arrays) {
      const uint64_t bytes = a.data.size();
      out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      out.write(a.data.data(), std::streamsize(a.data.size()));
    }
    out << "\n  </AppendedData>\n";
  }
  out << "</VTKFile>\n";

  out.flush();
  out.close();
  if (!out) throwInput(path + ": write failed (disk full or I/O error)");
  file.commit();
}

}  // namespace galm::io
