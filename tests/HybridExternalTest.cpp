// Hybrid layers on real CAD (label external, issue 19): the cylinder head, the DLR-F6 in
// its box and the ONERA M6 wing in its far field, with the layers of LayerExternalTest.cpp, merged by `--elements hybrid`
// (layers/HybridCells.h). At least 95% of the layer prisms must stay prisms, no cell may
// have a non-positive decomposition, no two cells may overlap, the mesh must be valid and
// conforming, the MSH file must read back through Gmsh with the same counts per kind, and
// in the SU2, CGNS and OpenFOAM files, read back by the tests' own readers, every cell must
// be positive and the volumes must sum to the tet mesh's (the same run before the merge)
// within 1e-9.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <cmath>
#include <memory>
#include <string>

#include "CgnsFile.h"
#include "MixedMeshes.h"
#include "SolverFiles.h"
#include "attrib/AttributeSet.h"
#include "common/Predicates.h"
#include "driver/Pipeline.h"
#include "io/CgnsWriter.h"
#include "io/FoamWriter.h"
#include "io/Su2Writer.h"
#include "layers/HybridCells.h"
#include "mesh/Topology.h"
#include "mesh/Verify.h"
#include "model/Model.h"
#include "surface/MshFile.h"
#include "ScratchDir.h"

using namespace galm;
using mesh::Entity;
using mesh::Topo;

namespace {

struct Case {
  const char* file;
  const char* attributes;
};

const Case kCases[] = {
    {"cylinder_head.stp", "faces:\n  - select: all\n    layers: {first: 0.01, count: 5, total: 0.15}\n"},
    {"dlr_f6_box_domain.brep",
     "faces:\n  - select: {inside: [-499, -699, -299, 999, 0.01, 299]}\n"
     "    layers: {first: 0.05, count: 10, total: 5}\n"},
    // The ONERA M6 wing (chord 1) in its half-sphere far field: every face near the wing;
    // the sharp trailing edge and the tip give wide blend fans.
    {"onera_m6_halfsphere_domain.igs",
     "size: 10\nfaces:\n  - select: {inside: [-3, -3, -3, 3, 3, 3]}\n    size: 0.04\n"
     "    layers: {first: 0.0005, count: 8, total: 0.02}\n"},
};

// The volume of every cell by the divergence theorem, each face a fan of triangles about
// its centroid (as OpenFOAM and most finite-volume codes take a quad): a face shared by two
// cells is the same surface for both, so the sum is the volume inside the boundary faces.
double meshVolume(const mesh::Mesh& m) {
  double v = 0;
  for (Entity c : m.entities(3)) {
    const mesh::EntityList cv = m.vertices(c);
    Vec3 cc = Vec3::Zero();
    for (Entity w : cv) cc += m.point(w);
    cc /= double(cv.size());
    for (int i = 0; i < mesh::downCountOf(c.topo); ++i) {
      // Face i in the element's local order, whose right-hand normal points out (Topology.h).
      const std::span<const int8_t> local = mesh::downVerticesOf(c.topo, i);
      Vec3 fc = Vec3::Zero();
      for (int8_t k : local) fc += m.point(cv[k]);
      fc /= double(local.size());
      for (size_t k = 0; k < local.size(); ++k)
        v += tetVolume(cc, m.point(cv[local[k]]), m.point(cv[local[(k + 1) % local.size()]]), fc);
    }
  }
  return v;
}

class HybridExternal : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(HybridExternal, LayerPrismsStayPrismsAndTheMeshKeepsItsVolume) {
  const Case& c = GetParam();
  const model::Model model = model::Model::load(std::string(GALM_EXTERNAL_DIR) + "/" + c.file);
  driver::PipelineOptions opt;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(
      attrib::parseAttributes(c.attributes, std::string(c.file) + ".yaml", model));
  driver::PipelineResult r = driver::runPipeline(model, opt);
  const double tets = meshVolume(r.mesh);
  driver::makeHybrid(model, r, Logger());
  ASSERT_TRUE(r.hybrid);
  const layers::HybridStats& h = *r.hybrid;
  EXPECT_GE(h.prisms, 0.95 * double(r.layerPrisms.size())) << c.file;
  EXPECT_TRUE(mesh::verify(r.mesh).ok()) << c.file;
  EXPECT_TRUE(driver::checkAgainstModel(r.mesh, model).empty()) << c.file;
  int bad = 0;
  for (Entity e : r.mesh.entities(3)) {
    const mesh::EntityList v = r.mesh.vertices(e);
    if (e.topo == Topo::Prism) {
      std::array<Vec3, 6> x;
      for (int k = 0; k < 6; ++k) x[size_t(k)] = r.mesh.point(v[k]);
      bad += !layers::prismDecompositionsPositive(x);
    } else if (e.topo == Topo::Pyramid) {
      std::array<Vec3, 5> x;
      for (int k = 0; k < 5; ++k) x[size_t(k)] = r.mesh.point(v[k]);
      bad += !layers::pyramidDecompositionsPositive(x);
    } else {
      bad += !(orient3d(r.mesh.point(v[0]), r.mesh.point(v[1]), r.mesh.point(v[2]), r.mesh.point(v[3])) > 0);
    }
  }
  EXPECT_EQ(bad, 0) << c.file;
  EXPECT_EQ(galm::testing::facesUsedTheSameWay(r.mesh), 0) << c.file;
  EXPECT_NEAR(meshVolume(r.mesh), tets, 1e-9 * tets) << c.file;
  const std::string path = galm::testing::scratch().file("hybrid_external.msh");
  surface::writeMsh(r.mesh, surface::PhysicalNames{}, path, r.layerOfTet, {}, r.layerOfPrism);
  const surface::MshContents back = surface::readMsh(path);
  std::filesystem::remove(path);
  for (Topo t : {Topo::Tet, Topo::Prism, Topo::Pyramid, Topo::Quad})
    EXPECT_EQ(back.mesh.count(t), r.mesh.count(t)) << c.file << " " << mesh::nameOf(t);
  // Each solver format read back by the test's own readers: every cell positive, and the
  // cells' volumes summing to the tet mesh's.
  const std::filesystem::path dir = galm::testing::scratch().path() / "hybrid_external";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto expectVolumes = [&](const std::vector<double>& cells, const char* format) {
    double sum = 0;
    int nonPositive = 0;
    for (double v : cells) sum += v, nonPositive += !(v > 0);
    EXPECT_EQ(nonPositive, 0) << c.file << " " << format;
    EXPECT_EQ(int(cells.size()), r.mesh.countDim(3)) << c.file << " " << format;
    EXPECT_NEAR(sum, tets, 1e-9 * tets) << c.file << " " << format;
  };
  {
    io::writeSu2(r.mesh, {}, (dir / "m.su2").string());
    const galm::testing::Su2File f = galm::testing::readSu2(dir / "m.su2");
    std::vector<double> cells;
    for (const std::vector<long>& e : f.elements) {
      std::vector<Vec3> x;
      for (size_t k = 1; k + 1 < e.size(); ++k) x.push_back(f.points[size_t(e[k])]);
      // VTK's wedge runs each triangle the other way (VtkCells.h): back to galm's order.
      if (e[0] == 13) x = {x[0], x[2], x[1], x[3], x[5], x[4]};
      cells.push_back(galm::testing::fanVolume(e[0] == 10 ? Topo::Tet : e[0] == 13 ? Topo::Prism : Topo::Pyramid, x));
    }
    expectVolumes(cells, "SU2");
  }
  {
    io::writeCgns(r.mesh, io::CgnsNames{}, (dir / "m.cgns").string());
    const galm::testing::CgnsFile f = galm::testing::readCgns((dir / "m.cgns").string());
    std::vector<double> cells;
    for (const auto& [type, list] : f.elements) {
      const Topo t = type == CGNS_ENUMV(TETRA_4)   ? Topo::Tet
                     : type == CGNS_ENUMV(PENTA_6) ? Topo::Prism
                     : type == CGNS_ENUMV(PYRA_5)  ? Topo::Pyramid
                                                   : Topo::Vertex;
      if (t == Topo::Vertex) continue;  // the boundary sections
      for (const auto& e : list) {
        std::vector<Vec3> x;
        for (cgsize_t k : e) x.push_back(f.points[size_t(k - 1)]);
        cells.push_back(galm::testing::fanVolume(t, x));
      }
    }
    expectVolumes(cells, "CGNS");
  }
  io::writeFoam(r.mesh, io::FoamPatches{}, (dir / "case").string());
  expectVolumes(galm::testing::foamCellVolumes(dir / "case"), "OpenFOAM");
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cases, HybridExternal, ::testing::ValuesIn(kCases));
