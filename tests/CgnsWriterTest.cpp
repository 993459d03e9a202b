// The CGNS writer (io/CgnsWriter.h), read back through libcgns's reading calls (not the
// writer's code) and checked by cgnscheck (Debian's cgns-convert): one cell of each kind
// positive by the SIDS convention, and a hybrid layer mesh built in code with its counts
// per kind, a boundary condition per boundary face with its family and type, and no error
// or warning from cgnscheck.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <cgnslib.h>

#include "HybridCube.h"
#include "MixedMeshes.h"
#include "io/CgnsWriter.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
namespace fs = std::filesystem;

namespace {

std::string run(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen((command + " 2>&1").c_str(), "r")) {
    std::array<char, 4096> buf;
    while (size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    ::pclose(p);
  }
  return out;
}

struct CgnsFile {
  std::vector<Vec3> points;
  std::map<int, std::vector<std::vector<cgsize_t>>> elements;  // element type -> connectivity (1-based)
  std::map<std::string, std::pair<int, cgsize_t>> bcs;         // name -> (type, points)
  std::map<std::string, int> familyBc;                         // family -> its BC type
};

CgnsFile readCgns(const fs::path& path) {
  CgnsFile f;
  int fn = 0;
  EXPECT_EQ(cg_open(path.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
  char name[33];
  cgsize_t size[3];
  EXPECT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
  const size_t points = static_cast<size_t>(size[0]);
  std::vector<double> x(points), y(points), z(points);
  cgsize_t lo = 1, hi = size[0];
  cg_coord_read(fn, 1, 1, "CoordinateX", CGNS_ENUMV(RealDouble), &lo, &hi, x.data());
  cg_coord_read(fn, 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &lo, &hi, y.data());
  cg_coord_read(fn, 1, 1, "CoordinateZ", CGNS_ENUMV(RealDouble), &lo, &hi, z.data());
  for (size_t i = 0; i < x.size(); ++i) f.points.emplace_back(x[i], y[i], z[i]);
  int sections = 0;
  cg_nsections(fn, 1, 1, &sections);
  for (int s = 1; s <= sections; ++s) {
    CGNS_ENUMT(ElementType_t) type;
    cgsize_t start, end;
    int nbndry, parent;
    cg_section_read(fn, 1, 1, s, name, &type, &start, &end, &nbndry, &parent);
    int npe = 0;
    cg_npe(type, &npe);
    std::vector<cgsize_t> conn(size_t((end - start + 1) * npe));
    cg_elements_read(fn, 1, 1, s, conn.data(), nullptr);
    for (size_t i = 0; i < conn.size(); i += size_t(npe))
      f.elements[int(type)].emplace_back(conn.begin() + long(i), conn.begin() + long(i) + npe);
  }
  int bcs = 0;
  cg_nbocos(fn, 1, 1, &bcs);
  for (int b = 1; b <= bcs; ++b) {
    CGNS_ENUMT(BCType_t) type;
    CGNS_ENUMT(PointSetType_t) ptset;
    cgsize_t npnts, normalListSize;
    int normalIndex[3], ndataset;
    CGNS_ENUMT(DataType_t) normalType;
    cg_boco_info(fn, 1, 1, b, name, &type, &ptset, &npnts, normalIndex, &normalListSize, &normalType, &ndataset);
    f.bcs[name] = {int(type), npnts};
  }
  int families = 0;
  cg_nfamilies(fn, 1, &families);
  for (int k = 1; k <= families; ++k) {
    int nbc = 0, ngeo = 0;
    cg_family_read(fn, 1, k, name, &nbc, &ngeo);
    if (nbc > 0) {
      char bcName[33];
      CGNS_ENUMT(BCType_t) type;
      cg_fambc_read(fn, 1, k, 1, bcName, &type);
      f.familyBc[name] = int(type);
    }
  }
  cg_close(fn);
  return f;
}

double det(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// Positive by the SIDS node orders: TETRA_4 with (1,2,3) turning about the normal toward 4;
// PENTA_6 with (1,2,3) turning about the normal toward (4,5,6); PYRA_5 with the base
// (1,2,3,4) turning about the normal toward the apex 5.
bool sidsPositive(int type, const std::vector<cgsize_t>& e, const std::vector<Vec3>& p) {
  auto x = [&](int k) { return p[size_t(e[size_t(k)] - 1)]; };
  if (type == CGNS_ENUMV(TETRA_4)) return det(x(1) - x(0), x(2) - x(0), x(3) - x(0)) > 0;
  if (type == CGNS_ENUMV(PENTA_6)) return (x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0)) > 0;
  if (type == CGNS_ENUMV(PYRA_5)) return (x(2) - x(0)).cross(x(3) - x(1)).dot(x(4) - x(0)) > 0;
  return false;
}

fs::path file(const std::string& name) { return fs::path(GALM_BINARY_DIR) / ("cgns_" + name + ".cgns"); }

void expectOneCell(Topo t, const std::vector<Vec3>& corners, int type) {
  const mesh::Mesh m = galm::testing::oneCell(t, corners);
  const fs::path path = file(std::to_string(type));
  io::writeCgns(m, io::CgnsNames{{"wall", "in"}, {"fluid"}, {{0, io::BoundaryKind::Wall}, {1, io::BoundaryKind::Inflow}}},
                path.string());
  const CgnsFile f = readCgns(path);
  ASSERT_EQ(f.elements.count(type), 1u);
  ASSERT_EQ(f.elements.at(type).size(), 1u);
  EXPECT_TRUE(sidsPositive(type, f.elements.at(type)[0], f.points));
  EXPECT_EQ(int(f.bcs.size()), m.countDim(2));
  EXPECT_EQ(f.familyBc.at("wall"), int(CGNS_ENUMV(BCWall)));
  EXPECT_EQ(f.familyBc.at("in"), int(CGNS_ENUMV(BCInflow)));
  EXPECT_EQ(f.familyBc.at("face_2"), int(CGNS_ENUMV(BCTypeNull)));
  const std::string out = run(GALM_CGNSCHECK " " + path.string());
  EXPECT_NE(out.find("checking complete"), std::string::npos) << out;
  EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  EXPECT_EQ(out.find("WARNING"), std::string::npos) << out;
  fs::remove(path);
}

TEST(CgnsWriter, ATetIsAPositiveTetra4) {
  expectOneCell(Topo::Tet, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, CGNS_ENUMV(TETRA_4));
}

TEST(CgnsWriter, APrismIsAPositivePenta6) {
  expectOneCell(Topo::Prism, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)},
                CGNS_ENUMV(PENTA_6));
}

TEST(CgnsWriter, APyramidIsAPositivePyra5) {
  expectOneCell(Topo::Pyramid, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 1)},
                CGNS_ENUMV(PYRA_5));
}

// Layers on a cube in a box, as hybrid cells: the sections hold galm's counts per kind,
// every boundary face element is in its face's boundary condition, and cgnscheck passes it.
TEST(CgnsWriter, AHybridLayerMeshKeepsItsCountsAndPassesCgnscheck) {
  const driver::PipelineResult r = galm::testing::hybridCubeInBox();
  ASSERT_TRUE(r.hybrid);
  const fs::path path = file("cube");
  io::writeCgns(r.mesh, io::CgnsNames{}, path.string());
  const CgnsFile f = readCgns(path);
  auto count = [&](int type) { return f.elements.count(type) ? int(f.elements.at(type).size()) : 0; };
  EXPECT_EQ(count(CGNS_ENUMV(TETRA_4)), r.mesh.count(Topo::Tet));
  EXPECT_EQ(count(CGNS_ENUMV(PENTA_6)), r.mesh.count(Topo::Prism));
  EXPECT_EQ(count(CGNS_ENUMV(PYRA_5)), r.mesh.count(Topo::Pyramid));
  int boundaryFaces = 0;
  for (Entity e : r.mesh.entities(2)) boundaryFaces += r.mesh.up(e).size() == 1;
  cgsize_t inBcs = 0;
  for (const auto& [name, bc] : f.bcs) inBcs += bc.second;
  EXPECT_EQ(inBcs, boundaryFaces);
  EXPECT_EQ(count(CGNS_ENUMV(TRI_3)) + count(CGNS_ENUMV(QUAD_4)), boundaryFaces);
  for (const auto& [type, list] : f.elements)
    if (type == CGNS_ENUMV(TETRA_4) || type == CGNS_ENUMV(PENTA_6) || type == CGNS_ENUMV(PYRA_5))
      for (const auto& e : list) EXPECT_TRUE(sidsPositive(type, e, f.points));
  const std::string out = run(GALM_CGNSCHECK " " + path.string());
  EXPECT_NE(out.find("checking complete"), std::string::npos) << out;
  EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  EXPECT_EQ(out.find("WARNING"), std::string::npos) << out;
  fs::remove(path);
}

}  // namespace
