#include "io/Su2Writer.h"

#include <cctype>
#include <fstream>
#include <iomanip>
#include <map>

#include "common/AtomicFile.h"
#include "common/Error.h"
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
  std::map<std::string, int> used;  // marker names already given
  for (const auto& [tag, faces] : onFace) {
    // A marker tag is one word (SU2's config names it): blanks become '_', and a CAD name
    // given to several faces gets the face tag appended.
    std::string name =
        size_t(tag) < faceNames.size() && !faceNames[size_t(tag)].empty() ? faceNames[size_t(tag)] : "face_" + std::to_string(tag);
    for (char& c : name)
      if (std::isspace(static_cast<unsigned char>(c)) || c == '=' || c == ',') c = '_';
    if (used[name]++ > 0) name += "_" + std::to_string(tag);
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
