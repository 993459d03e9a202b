// The SU2 writer (io/Su2Writer.h), read back by a parser of the test's own (not the
// writer's code): counts per VTK type, points, markers and their names, and each element
// kind positive by VTK's documented convention, which SU2 uses.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "MixedMeshes.h"
#include "SolverFiles.h"
#include "common/Error.h"
#include "io/Su2Writer.h"
#include "mesh/Mesh.h"
#include "ScratchDir.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
namespace fs = std::filesystem;

namespace {

double det(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// Positive by VTK's conventions (vtkCellType.h and the cells' documentation): a tetra with
// det[x1-x0, x2-x0, x3-x0] > 0; a wedge whose face (0,1,2) has its right-hand normal
// pointing away from (3,4,5); a pyramid whose base (0,1,2,3) has it toward the apex 4.
bool vtkPositive(const std::vector<long>& e, const std::vector<Vec3>& p) {
  auto x = [&](int k) { return p[size_t(e[size_t(k + 1)])]; };
  switch (e[0]) {
    case 10: return det(x(1) - x(0), x(2) - x(0), x(3) - x(0)) > 0;
    case 13: return (x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0)) < 0;
    case 14: return (x(2) - x(0)).cross(x(3) - x(1)).dot(x(4) - x(0)) > 0;
  }
  return false;
}

void expectPositiveCell(Topo t, const std::vector<Vec3>& corners, long vtkType, int faces) {
  const mesh::Mesh m = galm::testing::oneCell(t, corners);
  const fs::path file = galm::testing::scratch().path() / ("su2_" + std::to_string(vtkType) + ".su2");
  io::writeSu2(m, {"wall", "in let"}, file.string());
  const galm::testing::Su2File f = galm::testing::readSu2(file);
  EXPECT_EQ(f.dim, 3);
  ASSERT_EQ(f.elements.size(), 1u);
  EXPECT_EQ(f.elements[0][0], vtkType);
  EXPECT_EQ(f.elements[0].size(), corners.size() + 2);  // type, nodes, index
  EXPECT_EQ(f.points.size(), corners.size());
  EXPECT_TRUE(vtkPositive(f.elements[0], f.points)) << "VTK type " << vtkType;
  EXPECT_EQ(int(f.markers.size()), faces);
  EXPECT_TRUE(f.markers.count("wall"));
  EXPECT_TRUE(f.markers.count("in_let"));  // one word: blanks become '_'
  EXPECT_TRUE(f.markers.count("face_2"));
  fs::remove(file);
}

TEST(Su2Writer, ATetIsPositiveInVtkOrderWithAMarkerPerFace) {
  expectPositiveCell(Topo::Tet, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, 10, 4);
}

TEST(Su2Writer, APrismIsAPositiveVtkWedge) {
  expectPositiveCell(Topo::Prism,
                     {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)}, 13, 5);
}

TEST(Su2Writer, APyramidIsAPositiveVtkPyramid) {
  expectPositiveCell(Topo::Pyramid,
                     {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 1)}, 14, 5);
}

TEST(Su2Writer, FacesBetweenTwoRegionsHaveNoMarker) {
  mesh::Mesh m;
  std::vector<Entity> v;
  for (Vec3 x : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
    v.push_back(m.createVertex(x, EntityId{3, 0}));
  m.buildEntity(Topo::Tet, EntityId{3, 0}, std::vector<Entity>{v[0], v[1], v[2], v[3]});
  m.buildEntity(Topo::Tet, EntityId{3, 1}, std::vector<Entity>{v[0], v[2], v[1], v[4]});
  for (Entity f : m.entities(2)) m.reclassify(f, EntityId{2, m.up(f).size() == 2 ? 9 : 0});
  const fs::path file = galm::testing::scratch().path() / "su2_two.su2";
  io::writeSu2(m, {}, file.string());
  const galm::testing::Su2File f = galm::testing::readSu2(file);
  EXPECT_EQ(f.elements.size(), 2u);
  ASSERT_EQ(f.markers.size(), 1u);
  EXPECT_EQ(f.markers.begin()->first, "face_0");
  EXPECT_EQ(f.markers.begin()->second.size(), 6u);
  for (const auto& e : f.elements) EXPECT_TRUE(vtkPositive(e, f.points));
  fs::remove(file);
}

TEST(Su2Writer, AMissingFolderThrowsAndWritesNothing) {
  const mesh::Mesh m = galm::testing::oneCell(Topo::Tet, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  const fs::path file = galm::testing::scratch().path() / "no_such_folder" / "x.su2";
  EXPECT_THROW(io::writeSu2(m, {}, file.string()), Error);
  EXPECT_FALSE(fs::exists(file));
}

}  // namespace
