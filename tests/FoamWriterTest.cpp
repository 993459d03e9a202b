// The OpenFOAM polyMesh writer (io/FoamWriter.h), checked by OpenFOAM's own checkMesh: one
// cell of each kind (its faces must point out of their owner, as OpenFOAM's convention
// asks), and a hybrid layer mesh built in code, whose cell counts per kind checkMesh must
// report as galm made them, with "Mesh OK.". Registered only where checkMesh is installed
// (scripts/install-deps.sh installs Debian's openfoam).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>

#include "HybridCube.h"
#include "MixedMeshes.h"
#include "io/FoamWriter.h"
#include "model/Construct.h"
#include "ScratchDir.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;
namespace fs = std::filesystem;

namespace {

// checkMesh's output on the case folder `dir` (OpenFOAM's environment from its bashrc).
std::string checkMesh(const fs::path& dir) {
  const std::string command = "bash -c 'source " GALM_FOAM_BASHRC " >/dev/null 2>&1; " GALM_CHECKMESH " -case \"" +
                              dir.string() + "\" 2>&1'";
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    std::array<char, 4096> buf;
    while (size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    ::pclose(p);
  }
  return out;
}

// The count checkMesh gives for cells of `kind` ("prisms", "pyramids", "tetrahedra").
long cellsOf(const std::string& out, const std::string& kind) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("\\n\\s*" + kind + ":\\s*([0-9]+)"))) return -1;
  return std::stol(m[1]);
}

fs::path caseDir(const std::string& name) {
  const fs::path dir = galm::testing::scratch().path() / "foam_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

void expectOneCellOk(Topo t, const std::vector<Vec3>& corners, const std::string& kind) {
  const mesh::Mesh m = galm::testing::oneCell(t, corners);
  const fs::path dir = caseDir(kind);
  io::writeFoam(m, io::FoamPatches{}, dir.string());
  const std::string out = checkMesh(dir);
  EXPECT_NE(out.find("Mesh OK."), std::string::npos) << out;
  EXPECT_EQ(cellsOf(out, kind), 1) << out;
  EXPECT_NE(out.find("Face pyramids OK."), std::string::npos) << out;  // faces out of their owner
}

TEST(FoamWriter, ATetPassesCheckMesh) {
  expectOneCellOk(Topo::Tet, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, "tetrahedra");
}

TEST(FoamWriter, APrismPassesCheckMesh) {
  expectOneCellOk(Topo::Prism, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)},
                  "prisms");
}

TEST(FoamWriter, APyramidPassesCheckMesh) {
  expectOneCellOk(Topo::Pyramid, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0.5, 0.5, 1)},
                  "pyramids");
}

// The kinds of the boundary: wall and symmetry patches, an inflow a patch in group inflow,
// a face without a kind a plain patch; checkMesh takes all four.
TEST(FoamWriter, BoundaryKindsBecomePatchTypesAndGroups) {
  const mesh::Mesh m = galm::testing::oneCell(Topo::Tet, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  io::FoamPatches patches;
  patches.faceNames = {"hull", "mid plane", "inlet"};
  patches.kinds = {{0, io::BoundaryKind::Wall}, {1, io::BoundaryKind::Symmetry}, {2, io::BoundaryKind::Inflow}};
  const fs::path dir = caseDir("kinds");
  io::writeFoam(m, patches, dir.string());
  std::ifstream in(dir / "constant" / "polyMesh" / "boundary");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto patch = [&](const std::string& name) {
    const size_t at = text.find("    " + name + "\n");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('}', at) - at);
  };
  EXPECT_NE(patch("hull").find("type            wall;"), std::string::npos) << text;
  EXPECT_NE(patch("mid_plane").find("type            symmetry;"), std::string::npos) << text;
  EXPECT_NE(patch("inlet").find("type            patch;"), std::string::npos) << text;
  EXPECT_NE(patch("inlet").find("List<word> 2(patch inflow);"), std::string::npos) << text;
  EXPECT_NE(patch("face_3").find("type            patch;"), std::string::npos) << text;
  const std::string out = checkMesh(dir);
  EXPECT_NE(out.find("Mesh OK."), std::string::npos) << out;
}

// Layers on a cube in a box, as hybrid cells: checkMesh counts the prisms, pyramids and
// tets galm made, the patches are the boundary faces (the cube's walls), and the mesh is OK.
TEST(FoamWriter, AHybridLayerMeshPassesCheckMeshWithItsCounts) {
  const driver::PipelineResult r = galm::testing::hybridCubeInBox();
  ASSERT_TRUE(r.hybrid);
  io::FoamPatches patches;
  const model::Model m = model::makeCubeInBox(1.0, 3.0);
  for (int f = 0; f < m.count(2); ++f)
    if (m.centroid(EntityId{2, f}).cwiseAbs().maxCoeff() < 1.01) patches.kinds[f] = io::BoundaryKind::Wall;
  const fs::path dir = caseDir("cube");
  io::writeFoam(r.mesh, patches, dir.string());
  const std::string out = checkMesh(dir);
  EXPECT_NE(out.find("Mesh OK."), std::string::npos) << out;
  EXPECT_EQ(cellsOf(out, "prisms"), r.mesh.count(Topo::Prism)) << out;
  EXPECT_EQ(cellsOf(out, "pyramids"), r.mesh.count(Topo::Pyramid)) << out;
  EXPECT_EQ(cellsOf(out, "tetrahedra"), r.mesh.count(Topo::Tet)) << out;
  EXPECT_GT(r.mesh.count(Topo::Prism), 0);
  EXPECT_NE(out.find("Upper triangular ordering OK."), std::string::npos) << out;
}

}  // namespace
