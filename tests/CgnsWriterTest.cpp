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
#include "CgnsFile.h"
#include "io/CgnsWriter.h"
#include "ScratchDir.h"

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

fs::path file(const std::string& name) { return galm::testing::scratch().path() / ("cgns_" + name + ".cgns"); }

void expectOneCell(Topo t, const std::vector<Vec3>& corners, int type) {
  const mesh::Mesh m = galm::testing::oneCell(t, corners);
  const fs::path path = file(std::to_string(type));
  io::writeCgns(m, io::CgnsNames{{"wall", "in"}, {"fluid"}, {{0, io::BoundaryKind::Wall}, {1, io::BoundaryKind::Inflow}}},
                path.string());
  const galm::testing::CgnsFile f = galm::testing::readCgns(path);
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
  const galm::testing::CgnsFile f = galm::testing::readCgns(path);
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
