#include "io/CgnsWriter.h"

#include <map>

#include <cgnslib.h>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "io/BoundaryNames.h"

namespace galm::io {

using mesh::Entity;
using mesh::Topo;

namespace {

// Throws Error(Input) naming the file and libcgns's last message if `status` is an error.
void check(int status, const std::string& path, const char* what) {
  if (status != CG_OK) throwInput(path + ": CGNS " + what + " failed (" + cg_get_error() + ")");
}

CGNS_ENUMT(ElementType_t) cgnsType(Topo t) {
  switch (t) {
    case Topo::Triangle: return CGNS_ENUMV(TRI_3);
    case Topo::Quad: return CGNS_ENUMV(QUAD_4);
    case Topo::Tet: return CGNS_ENUMV(TETRA_4);
    case Topo::Prism: return CGNS_ENUMV(PENTA_6);
    case Topo::Pyramid: return CGNS_ENUMV(PYRA_5);
    default: return CGNS_ENUMV(ElementTypeNull);
  }
}

CGNS_ENUMT(BCType_t) bcType(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::Wall: return CGNS_ENUMV(BCWall);
    case BoundaryKind::Symmetry: return CGNS_ENUMV(BCSymmetryPlane);
    case BoundaryKind::Inflow: return CGNS_ENUMV(BCInflow);
    case BoundaryKind::Outflow: return CGNS_ENUMV(BCOutflow);
    case BoundaryKind::Farfield: return CGNS_ENUMV(BCFarfield);
    case BoundaryKind::None: break;
  }
  return CGNS_ENUMV(BCTypeNull);
}

// CGNS node names hold at most 32 characters: a longer one keeps its start and gets the
// tag, so that names stay unique.
std::string fit(const std::string& name, int tag) {
  if (name.size() <= 32) return name;
  const std::string suffix = "_" + std::to_string(tag);
  return name.substr(0, 32 - suffix.size()) + suffix;
}

}  // namespace

void writeCgns(const mesh::Mesh& m, const CgnsNames& names, const std::string& path) {
  AtomicFile file(path);
  int fn = 0, base = 0, zone = 0;
  check(cg_open(file.tempPath().c_str(), CG_MODE_WRITE, &fn), path, "open");
  struct Closer {
    int fn;
    ~Closer() { cg_close(fn); }
  };
  std::vector<cgsize_t> nodeOf(size_t(m.capacity(Topo::Vertex)), 0);
  std::vector<double> x, y, z;
  for (Entity v : m.entities(0)) {
    nodeOf[size_t(v.index)] = cgsize_t(x.size()) + 1;  // 1-based
    x.push_back(m.point(v).x());
    y.push_back(m.point(v).y());
    z.push_back(m.point(v).z());
  }
  const std::vector<Entity> cells = m.entities(3);
  {
    Closer closer{fn};
    check(cg_base_write(fn, "Base", 3, 3, &base), path, "base");
    // The model's units are not known here (CAD files carry their own): data are in model
    // units, which CGNS calls normalized by an unknown dimensional scale.
    check(cg_goto(fn, base, "end"), path, "goto");
    check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), path, "data class");
    cgsize_t size[3] = {cgsize_t(x.size()), cgsize_t(cells.size()), 0};
    check(cg_zone_write(fn, base, "Zone", size, CGNS_ENUMV(Unstructured), &zone), path, "zone");
    int c = 0;
    check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &c), path, "coordinates");
    check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &c), path, "coordinates");
    check(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateZ", z.data(), &c), path, "coordinates");
    // The coordinates are lengths: exponent 1 of length, 0 of mass, time, temperature, angle.
    const double length[5] = {0, 1, 0, 0, 0};
    for (int k = 1; k <= 3; ++k) {
      check(cg_goto(fn, base, "Zone_t", zone, "GridCoordinates_t", 1, "DataArray_t", k, "end"), path, "goto");
      check(cg_exponents_write(CGNS_ENUMV(RealDouble), length), path, "exponents");
    }
    // Element numbers run over all sections: the cells first, then the boundary faces.
    cgsize_t next = 1;
    std::map<int, std::vector<cgsize_t>> cellsOfRegion;
    auto section = [&](const std::string& name, Topo t, const std::vector<Entity>& list) {
      std::vector<cgsize_t> conn;
      for (Entity e : list)
        for (Entity v : m.vertices(e)) conn.push_back(nodeOf[size_t(v.index)]);
      int s = 0;
      const cgsize_t first = next, last = next + cgsize_t(list.size()) - 1;
      check(cg_section_write(fn, base, zone, name.c_str(), cgnsType(t), first, last, 0, conn.data(), &s), path,
            "element section");
      next = last + 1;
      return first;
    };
    for (Topo t : {Topo::Tet, Topo::Prism, Topo::Pyramid}) {
      std::vector<Entity> list;
      for (Entity e : cells)
        if (e.topo == t) list.push_back(e);
      if (list.empty()) continue;
      const cgsize_t first = section(t == Topo::Tet ? "Tetra" : t == Topo::Prism ? "Penta" : "Pyra", t, list);
      for (size_t i = 0; i < list.size(); ++i) {
        const EntityId on = m.classification(list[i]);
        cellsOfRegion[on.dim == 3 ? on.tag : -1].push_back(first + cgsize_t(i));
      }
    }
    // The boundary: faces on model faces with one cell, a section per face and kind.
    std::map<int, std::map<Topo, std::vector<Entity>>> onFace;
    for (Entity f : m.entities(2))
      if (m.classification(f).dim == 2 && m.up(f).size() == 1) onFace[m.classification(f).tag][f.topo].push_back(f);
    int faceCount = int(names.faceNames.size());
    for (const auto& [tag, kinds] : onFace) faceCount = std::max(faceCount, tag + 1);
    const std::vector<std::string> faceName = boundaryNames(names.faceNames, faceCount);
    for (const auto& [tag, kinds] : onFace) {
      std::vector<cgsize_t> elements;
      for (const auto& [t, list] : kinds) {
        const cgsize_t first = section(fit(faceName[size_t(tag)] + (t == Topo::Quad ? "_quads" : "_triangles"), tag), t, list);
        for (size_t i = 0; i < list.size(); ++i) elements.push_back(first + cgsize_t(i));
      }
      const std::string name = fit(faceName[size_t(tag)], tag);
      int family = 0, fambc = 0, bc = 0;
      check(cg_family_write(fn, base, name.c_str(), &family), path, "family");
      const auto kind = names.kinds.find(tag);
      check(cg_fambc_write(fn, base, family, "FamBC", bcType(kind == names.kinds.end() ? BoundaryKind::None : kind->second),
                           &fambc),
            path, "family boundary condition");
      check(cg_boco_write(fn, base, zone, name.c_str(), CGNS_ENUMV(FamilySpecified), CGNS_ENUMV(PointList),
                          cgsize_t(elements.size()), elements.data(), &bc),
            path, "boundary condition");
      check(cg_boco_gridlocation_write(fn, base, zone, bc, CGNS_ENUMV(FaceCenter)), path, "boundary location");
      check(cg_goto(fn, base, "Zone_t", zone, "ZoneBC_t", 1, "BC_t", bc, "end"), path, "goto");
      check(cg_famname_write(name.c_str()), path, "family name");
    }
    // The regions: a family each, and a subregion listing its cells with that family.
    const std::vector<std::string> regionName =
        boundaryNames(names.regionNames, std::max(int(names.regionNames.size()),
                                                  cellsOfRegion.empty() ? 0 : cellsOfRegion.rbegin()->first + 1));
    for (const auto& [region, list] : cellsOfRegion) {
      // (A region's family must not share a face family's name.)
      const std::string name = fit("region_" + (region >= 0 && names.regionNames.size() > size_t(region) &&
                                                        !names.regionNames[size_t(region)].empty()
                                                    ? regionName[size_t(region)]
                                                    : std::to_string(region)),
                                   region);
      int family = 0, sub = 0;
      check(cg_family_write(fn, base, name.c_str(), &family), path, "region family");
      check(cg_subreg_ptset_write(fn, base, zone, name.c_str(), 3, CGNS_ENUMV(CellCenter), CGNS_ENUMV(PointList),
                                  cgsize_t(list.size()), list.data(), &sub),
            path, "region subregion");
      check(cg_goto(fn, base, "Zone_t", zone, "ZoneSubRegion_t", sub, "end"), path, "goto");
      check(cg_famname_write(name.c_str()), path, "region family name");
    }
  }
  file.commit();
}

}  // namespace galm::io
