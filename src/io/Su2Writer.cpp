#include "io/Su2Writer.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <map>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "io/BoundaryNames.h"
#include "io/VtkCells.h"

namespace galm::io {

using mesh::Entity;

void writeSu2(const mesh::Mesh& m, const std::vector<std::string>& faceNames, const std::string& path) {
  AtomicFile file(path);
  std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
  if (!out) throwInput(path + ": cannot open '" + file.tempPath() + "' for writing");
  out << std::setprecision(17);
  std::vector<int64_t> pointId(size_t(m.capacity(mesh::Topo::Vertex)), -1);
  int64_t points = 0;
  for (Entity v : m.entities(0)) pointId[size_t(v.index)] = points++;
  auto nodes = [&](Entity e, const CellKind& k) {
    const mesh::EntityList v = m.vertices(e);
    for (int i = 0; i < k.nodes; ++i) out << ' ' << pointId[size_t(v[k.order[i]].index)];
  };
  out << "% " << path << ": written by galm (SU2 native format)\nNDIME= 3\n";
  int64_t cells = 0;
  for (const CellKind& k : kVolumeKinds) cells += m.count(k.topo);
  out << "NELEM= " << cells << "\n";
  int64_t id = 0;
  for (const CellKind& k : kVolumeKinds)
    for (Entity e : m.entities(3))
      if (e.topo == k.topo) {
        out << k.vtkType;
        nodes(e, k);
        out << ' ' << id++ << "\n";
      }
  out << "NPOIN= " << points << "\n";
  for (Entity v : m.entities(0)) {
    const Vec3& x = m.point(v);
    out << x.x() << ' ' << x.y() << ' ' << x.z() << ' ' << pointId[size_t(v.index)] << "\n";
  }
  // The boundary: faces on model faces with one cell (a face between two regions has two).
  std::map<int, std::vector<Entity>> onFace;
  for (Entity f : m.entities(2))
    if (m.classification(f).dim == 2 && m.up(f).size() == 1) onFace[m.classification(f).tag].push_back(f);
  out << "NMARK= " << onFace.size() << "\n";
  int faceCount = int(faceNames.size());
  for (const auto& [tag, faces] : onFace) faceCount = std::max(faceCount, tag + 1);
  const std::vector<std::string> names = boundaryNames(faceNames, faceCount);
  for (const auto& [tag, faces] : onFace) {
    const std::string& name = names[size_t(tag)];
    out << "MARKER_TAG= " << name << "\nMARKER_ELEMS= " << faces.size() << "\n";
    for (Entity f : faces)
      for (const CellKind& k : kFaceKinds)
        if (f.topo == k.topo) {
          out << k.vtkType;
          nodes(f, k);
          out << "\n";
        }
  }
  out.flush();
  out.close();
  if (!out) throwInput(path + ": write failed (disk full or I/O error)");
  file.commit();
}

}  // namespace galm::io
