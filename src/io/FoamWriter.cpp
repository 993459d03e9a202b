#include "io/FoamWriter.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <unistd.h>

#include "common/Error.h"
#include "io/BoundaryNames.h"

namespace galm::io {

using mesh::Entity;
namespace fs = std::filesystem;

namespace {

// The FoamFile header of one polyMesh file.
void header(std::ostream& out, const char* cls, const char* object, const std::string& note = {}) {
  out << "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       " << cls << ";\n";
  if (!note.empty()) out << "    note        \"" << note << "\";\n";
  out << "    location    \"constant/polyMesh\";\n    object      " << object << ";\n}\n\n";
}

// Opens `path` for writing or throws naming it.
std::ofstream open(const fs::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throwInput(path.string() + ": cannot open for writing");
  out << std::setprecision(17);
  return out;
}

void close(std::ofstream& out, const fs::path& path) {
  out.flush();
  out.close();
  if (!out) throwInput(path.string() + ": write failed (disk full or I/O error)");
}

struct Face {
  Entity e;
  int owner = -1, neighbour = -1;  // cell ids; neighbour -1 on the boundary
  int patch = -1;                  // model face tag on the boundary
  bool flip = false;               // its vertex order reversed, so its normal leaves the owner
};

}  // namespace

void writeFoam(const mesh::Mesh& m, const FoamPatches& patches, const std::string& caseDir) {
  const fs::path dir(caseDir);
  std::error_code ec;
  fs::create_directories(dir / "constant", ec);
  if (ec) throwInput(caseDir + ": cannot make the case folder (" + ec.message() + ")");

  // Cells: the volume elements in index order; their centroids orient the faces.
  std::map<Entity, int> cellId;
  std::vector<Vec3> centre;
  std::vector<int> regionOfCell;
  for (Entity c : m.entities(3)) {
    cellId.emplace(c, int(centre.size()));
    Vec3 x = Vec3::Zero();
    const mesh::EntityList v = m.vertices(c);
    for (Entity w : v) x += m.point(w);
    centre.push_back(x / double(v.size()));
    regionOfCell.push_back(m.classification(c).dim == 3 ? m.classification(c).tag : -1);
  }
  std::vector<Face> internal, boundary;
  for (Entity f : m.entities(2)) {
    const mesh::UpRange up = m.up(f);
    if (up.empty()) continue;  // (a surface mesh's faces: no cell)
    Face face{f};
    face.owner = cellId.at(up[0]);
    if (up.size() == 2) {
      face.neighbour = cellId.at(up[1]);
      if (face.neighbour < face.owner) std::swap(face.owner, face.neighbour);
    } else {
      const EntityId on = m.classification(f);
      if (on.dim != 2)
        throwMeshing(caseDir + ": a boundary face of the mesh lies on no model face (the mesh is not closed)");
      face.patch = on.tag;
    }
    // Newell's normal, against the owner's centroid.
    const mesh::EntityList v = m.vertices(f);
    Vec3 n = Vec3::Zero(), fc = Vec3::Zero();
    for (size_t i = 0; i < v.size(); ++i) {
      const Vec3 &a = m.point(v[i]), &b = m.point(v[(i + 1) % v.size()]);
      n += a.cross(b);
      fc += a;
    }
    fc /= double(v.size());
    face.flip = n.dot(fc - centre[size_t(face.owner)]) < 0;
    (up.size() == 2 ? internal : boundary).push_back(face);
  }
  std::sort(internal.begin(), internal.end(), [](const Face& a, const Face& b) {
    return std::pair(a.owner, a.neighbour) < std::pair(b.owner, b.neighbour);
  });
  std::stable_sort(boundary.begin(), boundary.end(), [](const Face& a, const Face& b) { return a.patch < b.patch; });

  std::vector<int64_t> pointId(size_t(m.capacity(mesh::Topo::Vertex)), -1);
  int64_t points = 0;
  for (Entity v : m.entities(0)) pointId[size_t(v.index)] = points++;

  // Into a temporary folder beside the polyMesh, renamed into place at the end.
  const fs::path target = dir / "constant" / "polyMesh";
  const fs::path temp = dir / "constant" / (".polyMesh.tmp-" + std::to_string(::getpid()));
  fs::remove_all(temp, ec);
  fs::create_directories(temp, ec);
  if (ec) throwInput(temp.string() + ": cannot make the folder (" + ec.message() + ")");
  struct Cleanup {
    fs::path p;
    bool done = false;
    ~Cleanup() {
      std::error_code e;
      if (!done) fs::remove_all(p, e);
    }
  } cleanup{temp};

  const std::string note = "nPoints:" + std::to_string(points) + " nCells:" + std::to_string(centre.size()) +
                           " nFaces:" + std::to_string(internal.size() + boundary.size()) +
                           " nInternalFaces:" + std::to_string(internal.size());
  {
    std::ofstream out = open(temp / "points");
    header(out, "vectorField", "points");
    out << points << "\n(\n";
    for (Entity v : m.entities(0)) {
      const Vec3& x = m.point(v);
      out << '(' << x.x() << ' ' << x.y() << ' ' << x.z() << ")\n";
    }
    out << ")\n";
    close(out, temp / "points");
  }
  {
    std::ofstream out = open(temp / "faces");
    header(out, "faceList", "faces");
    out << internal.size() + boundary.size() << "\n(\n";
    for (const std::vector<Face>* list : {&internal, &boundary})
      for (const Face& f : *list) {
        mesh::EntityList v = m.vertices(f.e);
        std::vector<Entity> order(v.begin(), v.end());
        if (f.flip) std::reverse(order.begin(), order.end());
        out << order.size() << '(';
        for (size_t i = 0; i < order.size(); ++i) out << (i ? " " : "") << pointId[size_t(order[i].index)];
        out << ")\n";
      }
    out << ")\n";
    close(out, temp / "faces");
  }
  {
    std::ofstream out = open(temp / "owner");
    header(out, "labelList", "owner", note);
    out << internal.size() + boundary.size() << "\n(\n";
    for (const std::vector<Face>* list : {&internal, &boundary})
      for (const Face& f : *list) out << f.owner << "\n";
    out << ")\n";
    close(out, temp / "owner");
  }
  {
    std::ofstream out = open(temp / "neighbour");
    header(out, "labelList", "neighbour", note);
    out << internal.size() << "\n(\n";
    for (const Face& f : internal) out << f.neighbour << "\n";
    out << ")\n";
    close(out, temp / "neighbour");
  }
  {
    int count = int(patches.faceNames.size());
    for (const Face& f : boundary) count = std::max(count, f.patch + 1);
    const std::vector<std::string> names = boundaryNames(patches.faceNames, count);
    std::vector<std::pair<int, std::pair<size_t, size_t>>> ranges;  // patch -> (start, size)
    for (size_t i = 0; i < boundary.size(); ++i) {
      if (ranges.empty() || ranges.back().first != boundary[i].patch)
        ranges.push_back({boundary[i].patch, {internal.size() + i, 0}});
      ++ranges.back().second.second;
    }
    std::ofstream out = open(temp / "boundary");
    header(out, "polyBoundaryMesh", "boundary");
    out << ranges.size() << "\n(\n";
    for (const auto& [patch, range] : ranges) {
      const auto it = patches.kinds.find(patch);
      const BoundaryKind kind = it == patches.kinds.end() ? BoundaryKind::None : it->second;
      const std::string type = kind == BoundaryKind::Wall ? "wall" : kind == BoundaryKind::Symmetry ? "symmetry" : "patch";
      const std::string groups = kind == BoundaryKind::None || type != "patch" ? "1(" + type + ")"
                                                                                : "2(patch " + std::string(nameOf(kind)) + ")";
      out << "    " << names[size_t(patch)] << "\n    {\n        type            " << type
          << ";\n        inGroups        List<word> " << groups << ";\n        nFaces          " << range.second
          << ";\n        startFace       " << range.first << ";\n    }\n";
    }
    out << ")\n";
    close(out, temp / "boundary");
  }
  {
    // One cell zone per model region.
    std::map<int, std::vector<int>> zones;
    for (size_t c = 0; c < regionOfCell.size(); ++c) zones[regionOfCell[c]].push_back(int(c));
    std::ofstream out = open(temp / "cellZones");
    header(out, "regIOobject", "cellZones");
    out << zones.size() << "\n(\n";
    for (const auto& [region, cells] : zones) {
      const std::string name = region >= 0 && size_t(region) < patches.regionNames.size() &&
                                       !patches.regionNames[size_t(region)].empty()
                                   ? boundaryNames({patches.regionNames[size_t(region)]}, 1)[0]
                                   : "region_" + std::to_string(region);
      out << name << "\n{\n    type cellZone;\ncellLabels      List<label> " << cells.size() << "\n(\n";
      for (int c : cells) out << c << "\n";
      out << ")\n;\n}\n";
    }
    out << ")\n";
    close(out, temp / "cellZones");
  }
  fs::remove_all(target, ec);
  fs::rename(temp, target, ec);
  if (ec) throwInput(target.string() + ": cannot move the polyMesh into place (" + ec.message() + ")");
  cleanup.done = true;
  // A minimal system folder (controlDict, fvSchemes, fvSolution) where the case has none,
  // so that checkMesh and the other utilities run on it as it is.
  fs::create_directories(dir / "system", ec);
  auto dictionary = [&](const char* name, const std::string& body) {
    const fs::path file = dir / "system" / name;
    if (fs::exists(file)) return;
    std::ofstream out = open(file);
    out << "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
           "    object      " << name << ";\n}\n\n" << body;
    close(out, file);
  };
  dictionary("controlDict",
             "application     simpleFoam;\nstartFrom       startTime;\nstartTime       0;\nstopAt          endTime;\n"
             "endTime         1;\ndeltaT          1;\nwriteControl    timeStep;\nwriteInterval   1;\n");
  dictionary("fvSchemes",
             "ddtSchemes {}\ngradSchemes {}\ndivSchemes {}\nlaplacianSchemes {}\ninterpolationSchemes {}\n"
             "snGradSchemes {}\n");
  dictionary("fvSolution", "");
}

}  // namespace galm::io
