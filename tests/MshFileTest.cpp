#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "common/Error.h"
#include "driver/Pipeline.h"
#include "io/QualityReport.h"
#include "mesh/Verify.h"
#include "model/Construct.h"
#include "surface/MshFile.h"
#include "ScratchDir.h"

using namespace galm;

TEST(MshFile, RoundTripKeepsCountsClassificationAndNames) {
  model::Model two = model::makeTwoBoxes();
  driver::PipelineOptions opt;
  opt.surface.size = 0.3;
  auto r = driver::runPipeline(two, opt);
  std::string path = galm::testing::scratch().file("roundtrip.msh");
  std::filesystem::remove(path);
  surface::PhysicalNames names;
  names.regions = {"left", ""};
  surface::writeMsh(r.mesh, names, path);
  ASSERT_TRUE(std::filesystem::exists(path));
  surface::MshContents back = surface::readMsh(path);
  EXPECT_EQ(back.mesh.count(mesh::Topo::Tet), r.mesh.count(mesh::Topo::Tet));
  EXPECT_EQ(back.mesh.count(mesh::Topo::Vertex), r.mesh.count(mesh::Topo::Vertex));
  int boundary = 0, back2 = 0;
  for (auto t : r.mesh.entities(2)) boundary += r.mesh.classification(t).dim == 2;
  for (auto t : back.mesh.entities(2)) back2 += back.mesh.classification(t).dim == 2;
  EXPECT_EQ(back2, boundary);
  EXPECT_TRUE(mesh::verify(back.mesh).ok()) << mesh::verify(back.mesh).summary();
  ASSERT_EQ(back.names.regions.size(), 2u);
  EXPECT_EQ(back.names.regions[0], "left");
  EXPECT_EQ(back.names.regions[1], "region_1");
  ASSERT_EQ(int(back.names.faces.size()), two.count(2));
  EXPECT_EQ(back.names.faces[3], "face_3");
  auto q0 = io::computeQualityReport(r.mesh), q1 = io::computeQualityReport(back.mesh);
  for (auto& [reg, vol] : q0.regionVolume) EXPECT_NEAR(q1.regionVolume[reg], vol, 1e-9 * vol);
}

TEST(MshFile, MissingAndBadFilesAreInputErrors) {
  try {
    surface::readMsh("/nonexistent/x.msh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.msh"), std::string::npos);
  }
  std::string bad = galm::testing::scratch().file("garbage.msh");
  {
    std::ofstream(bad) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 garbage";
  }
  EXPECT_THROW(surface::readMsh(bad), Error);
}

TEST(MshFile, WritingIntoAMissingFolderLeavesNothing) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  driver::PipelineOptions opt;
  opt.surface.size = 0.5;
  auto r = driver::runPipeline(box, opt);
  EXPECT_THROW(surface::writeMsh(r.mesh, {}, "/nonexistent-dir/out.msh"), Error);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-dir/out.msh"));
}

TEST(MshFile, GmshWorksAgainAfterAFailedRead) {
  // A failed gmsh::open leaves Gmsh "busy"; the session must restart it so that later
  // meshing in the same process still works.
  std::string bad = galm::testing::scratch().file("garbage2.msh");
  {
    std::ofstream(bad) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 garbage";
  }
  EXPECT_THROW(surface::readMsh(bad), Error);
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  driver::PipelineOptions opt;
  opt.surface.size = 0.5;
  auto r = driver::runPipeline(box, opt);
  EXPECT_GT(r.mesh.count(mesh::Topo::Tet), 0);
}

// The layer index of each tet survives the file as $ElementData "layer" (-1: no layer).
// The CAD file a mesh was made from is recorded at the end, after the layer data, and read
// back; a file that records none reads back with an empty path.
TEST(MshFile, ModelPathRoundTrips) {
  model::Model two = model::makeTwoBoxes();
  driver::PipelineOptions opt;
  opt.surface.size = 0.5;
  auto r = driver::runPipeline(two, opt);
  std::vector<int> layerOfTet(r.mesh.capacity(mesh::Topo::Tet), 1);
  const std::string path = galm::testing::scratch().file("roundtrip_model.msh");
  surface::writeMsh(r.mesh, {}, path, layerOfTet, "/data/cad files/two boxes.step");
  surface::MshContents back = surface::readMsh(path);
  EXPECT_EQ(back.modelPath, "/data/cad files/two boxes.step");
  EXPECT_EQ(back.mesh.count(mesh::Topo::Tet), r.mesh.count(mesh::Topo::Tet));
  EXPECT_FALSE(back.layerOfTet.empty());
  surface::writeMsh(r.mesh, {}, path);
  EXPECT_EQ(surface::readMsh(path).modelPath, "");
  EXPECT_THROW(surface::writeMsh(r.mesh, {}, path, {}, "two\nlines"), Error);
}

TEST(MshFile, LayerDataRoundTrips) {
  model::Model two = model::makeTwoBoxes();
  driver::PipelineOptions opt;
  opt.surface.size = 0.3;
  auto r = driver::runPipeline(two, opt);
  std::vector<int> layerOfTet(r.mesh.capacity(mesh::Topo::Tet), -1);
  for (auto t : r.mesh.entities(3)) layerOfTet[t.index] = t.index % 4 == 0 ? -1 : t.index % 5;
  std::string path = galm::testing::scratch().file("roundtrip_layers.msh");
  std::filesystem::remove(path);
  surface::writeMsh(r.mesh, {}, path, layerOfTet);
  {
    std::ifstream in(path);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(all.find("$MeshFormat\n4.1"), std::string::npos);
    EXPECT_NE(all.find("$ElementData\n1\n\"layer\""), std::string::npos);
    EXPECT_EQ(all.find("$Nodes"), all.rfind("$Nodes"));  // one mesh, not a second copy
  }
  surface::MshContents back = surface::readMsh(path);
  ASSERT_EQ(back.mesh.count(mesh::Topo::Tet), r.mesh.count(mesh::Topo::Tet));
  ASSERT_EQ(int(back.layerOfTet.size()), back.mesh.capacity(mesh::Topo::Tet));
  // Tets are renumbered by the file: match them by their sorted vertex points (rounded:
  // the file has 16 significant digits).
  auto key = [](const mesh::Mesh& m, mesh::Entity t) {
    std::vector<std::array<long long, 3>> p;
    for (auto v : m.vertices(t)) {
      std::array<long long, 3> q;
      for (int k = 0; k < 3; ++k) q[k] = std::llround(m.point(v)[k] * 1e9);
      p.push_back(q);
    }
    std::sort(p.begin(), p.end());
    return p;
  };
  std::map<std::vector<std::array<long long, 3>>, int> want;
  for (auto t : r.mesh.entities(3)) want[key(r.mesh, t)] = layerOfTet[t.index];
  int matched = 0, layered = 0;
  for (auto t : back.mesh.entities(3)) {
    auto it = want.find(key(back.mesh, t));
    ASSERT_NE(it, want.end());
    EXPECT_EQ(back.layerOfTet[t.index], it->second);
    ++matched;
    layered += back.layerOfTet[t.index] >= 0;
  }
  EXPECT_EQ(matched, r.mesh.count(mesh::Topo::Tet));
  EXPECT_GT(layered, 0);
  EXPECT_TRUE(mesh::verify(back.mesh).ok());

  // Without layer data the file has no $ElementData and reads back with none.
  surface::writeMsh(r.mesh, {}, path);
  EXPECT_TRUE(surface::readMsh(path).layerOfTet.empty());
}

// The text and binary encodings are the same file to a reader: the same vertices (exactly:
// both are exact, text through the shortest round-trip form), classification, parameters,
// elements and layer data.
TEST(MshFile, AsciiAndBinaryReadBackToTheSameMesh) {
  model::Model two = model::makeTwoBoxes();
  driver::PipelineOptions opt;
  opt.surface.size = 0.3;
  auto r = driver::runPipeline(two, opt);
  std::vector<int> layerOfTet(r.mesh.capacity(mesh::Topo::Tet), -1);
  for (auto t : r.mesh.entities(3)) layerOfTet[t.index] = t.index % 3;
  const std::string dir = galm::testing::scratch().file("msh_encodings");
  std::filesystem::create_directories(dir);
  const std::string bin = dir + "/binary.msh", text = dir + "/ascii.msh";
  surface::writeMsh(r.mesh, {}, bin, layerOfTet, "/model.step", {}, surface::MshEncoding::Binary);
  surface::writeMsh(r.mesh, {}, text, layerOfTet, "/model.step", {}, surface::MshEncoding::Ascii);
  {
    std::ifstream in(text);
    std::string head(18, '\0');
    in.read(head.data(), 18);
    EXPECT_EQ(head, "$MeshFormat\n4.1 0 ");
    std::ifstream inb(bin);
    inb.read(head.data(), 18);
    EXPECT_EQ(head, "$MeshFormat\n4.1 1 ");
  }
  const surface::MshContents a = surface::readMsh(bin), b = surface::readMsh(text);
  EXPECT_EQ(a.modelPath, "/model.step");
  EXPECT_EQ(b.modelPath, "/model.step");
  ASSERT_EQ(a.mesh.count(mesh::Topo::Vertex), r.mesh.count(mesh::Topo::Vertex));
  for (int dim = 0; dim <= 3; ++dim) {
    const auto ea = a.mesh.entities(dim), eb = b.mesh.entities(dim);
    ASSERT_EQ(ea.size(), eb.size()) << "dimension " << dim;
    for (size_t i = 0; i < ea.size(); ++i) {
      ASSERT_EQ(a.mesh.classification(ea[i]), b.mesh.classification(eb[i]));
      const auto va = a.mesh.vertices(ea[i]), vb = b.mesh.vertices(eb[i]);
      ASSERT_EQ(va.size(), vb.size());
      for (int k = 0; k < va.size(); ++k) {
        ASSERT_EQ(a.mesh.point(va[k]), b.mesh.point(vb[k]));
        ASSERT_EQ(a.mesh.param(va[k]), b.mesh.param(vb[k]));
      }
    }
  }
  EXPECT_EQ(a.layerOfTet, b.layerOfTet);
  // Every vertex of the original is in the file exactly, parameters included.
  std::map<std::array<double, 3>, Vec2> params;
  for (auto v : r.mesh.entities(0)) params[{r.mesh.point(v)[0], r.mesh.point(v)[1], r.mesh.point(v)[2]}] = r.mesh.param(v);
  for (auto v : a.mesh.entities(0)) {
    auto it = params.find({a.mesh.point(v)[0], a.mesh.point(v)[1], a.mesh.point(v)[2]});
    ASSERT_NE(it, params.end());
    if (a.mesh.classification(v).dim == 1 || a.mesh.classification(v).dim == 2) {
      EXPECT_EQ(it->second[0], a.mesh.param(v)[0]);
      if (a.mesh.classification(v).dim == 2) {
        EXPECT_EQ(it->second[1], a.mesh.param(v)[1]);
      }
    }
  }
}
