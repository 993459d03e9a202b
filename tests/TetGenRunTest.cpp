// TetGen run in a child process (volume/TetGenRun.h): its output comes back whole, and a
// failure inside TetGen is an Error(Meshing) in galm, whatever TetGen does on the way.
#include <gtest/gtest.h>
#include <tetgen.h>

#include <array>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "CliRun.h"
#include "ScratchDir.h"
#include "common/Error.h"
#include "volume/TetGenRun.h"

namespace galm {
namespace {

// Fills `in` with the boundary of the boxes given by their corners (12 triangles each).
void boxes(tetgenio& in, const std::vector<std::array<double, 6>>& list) {
  std::vector<double> points;
  std::vector<std::array<int, 3>> tris;
  for (const auto& b : list) {
    const int base = int(points.size() / 3);
    for (int k = 0; k < 8; ++k) {
      points.push_back(k & 1 ? b[3] : b[0]);
      points.push_back(k & 2 ? b[4] : b[1]);
      points.push_back(k & 4 ? b[5] : b[2]);
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      tris.push_back({base + q[0], base + q[1], base + q[2]});
      tris.push_back({base + q[0], base + q[2], base + q[3]});
    }
  }
  in.firstnumber = 0;
  in.numberofpoints = int(points.size() / 3);
  in.pointlist = new REAL[points.size()];
  for (size_t i = 0; i < points.size(); ++i) in.pointlist[i] = points[i];
  in.numberoffacets = int(tris.size());
  in.facetlist = new tetgenio::facet[tris.size()];
  for (size_t i = 0; i < tris.size(); ++i) {
    tetgenio::facet& f = in.facetlist[i];
    tetgenio::init(&f);
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3]{tris[i][0], tris[i][1], tris[i][2]};
  }
}

TEST(TetGenRun, ACubeComesBackWithItsPointsAndNeighbours) {
  tetgenio in;
  boxes(in, {{0, 0, 0, 1, 1, 1}});
  const volume::TetGenOutput out = volume::runTetGen("pYnzQ", in);
  ASSERT_GE(out.tetCount(), 5);  // a cube needs at least 5 tets
  ASSERT_EQ(out.pointCount(), 8);  // -Y and no quality: the corners only
  for (int i = 0; i < 24; ++i) EXPECT_EQ(out.points[size_t(i)], in.pointlist[i]);
  ASSERT_EQ(out.neighbours.size(), out.tets.size());
  // Every neighbour relation is mutual.
  for (int t = 0; t < out.tetCount(); ++t)
    for (int j = 0; j < 4; ++j) {
      const int n = out.neighbours[size_t(4 * t + j)];
      if (n < 0) continue;
      int back = 0;
      for (int k = 0; k < 4; ++k) back += out.neighbours[size_t(4 * n + k)] == t;
      EXPECT_EQ(back, 1);
    }
}

// Two boxes that overlap: their boundaries cross, which TetGen cannot mesh. However it
// fails (an error code, an assertion, a crash), galm gets an Error(Meshing) naming TetGen
// and goes on.
TEST(TetGenRun, ACrossingBoundaryIsAMeshingErrorNotACrash) {
  tetgenio in;
  boxes(in, {{0, 0, 0, 1, 1, 1}, {0.5, 0.25, 0.25, 1.5, 0.75, 0.75}});
  try {
    volume::runTetGen("pYnzQ", in);
    FAIL() << "TetGen meshed a crossing boundary";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Meshing);
    EXPECT_NE(std::string(e.what()).find("TetGen"), std::string::npos) << e.what();
  }
  // The process is whole: TetGen runs again.
  tetgenio again;
  boxes(again, {{0, 0, 0, 1, 1, 1}});
  EXPECT_GE(volume::runTetGen("pYnzQ", again).tetCount(), 5);
}

}  // namespace
// galm mesh --dump-tetgen writes what TetGen gets: TetGen on the dump with the switches the
// progress line gives makes as many tets as the fill's TetGen run (in model units rather
// than in the canonical frame TetGen decides otherwise on round-off).
TEST(TetGenRun, TheDumpedInputMakesTheFillsTets) {
  const std::filesystem::path dir = galm::testing::scratch().path() / "tetgen_dump";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const testing::CliRun r = testing::runGalm("mesh " + std::string(GALM_SAMPLES_DIR) + "/bracket.step --size 3 -o " +
                                             (dir / "b.msh").string() + " --dump-tetgen " + (dir / "cavity").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::smatch tets, switches;
  ASSERT_TRUE(std::regex_search(r.output, tets, std::regex("tetgen: ([0-9]+) tets"))) << r.output;
  ASSERT_TRUE(std::regex_search(r.output, switches, std::regex("switches ([A-Za-z0-9./]+)\\)"))) << r.output;
  tetgenio in;
  std::string base = (dir / "cavity").string();
  ASSERT_TRUE(in.load_plc(base.data(), int(tetgenbehavior::POLY)));
  const volume::TetGenOutput out = volume::runTetGen(switches[1].str(), in);
  EXPECT_EQ(out.tetCount(), std::stoi(tets[1].str()));
}

}  // namespace galm
