// Guards the link-order hazard: libgmsh.so exports its own modified copy of TetGen's
// tetgenmesh class, so libtet must be loaded before libgmsh or TetGen's calls bind to
// Gmsh's copy and corrupt the heap. The first test checks the load order of this very
// process; the second runs Gmsh and TetGen alternately in one process on real work.
#include <gtest/gtest.h>
#include <link.h>

#include <string>
#include <vector>

#include "driver/Pipeline.h"
#include "mesh/Verify.h"
#include "model/Construct.h"

using namespace galm;

namespace {
int collect(struct dl_phdr_info* info, size_t, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(info->dlpi_name ? info->dlpi_name : "");
  return 0;
}
}  // namespace

TEST(GmshTetgen, LibtetIsLoadedBeforeLibgmsh) {
  std::vector<std::string> libs;
  dl_iterate_phdr(collect, &libs);
  int tet = -1, gmsh = -1;
  for (int i = 0; i < int(libs.size()); ++i) {
    if (libs[i].find("libtet.so") != std::string::npos && tet < 0) tet = i;
    if (libs[i].find("libgmsh.so") != std::string::npos && gmsh < 0) gmsh = i;
  }
  ASSERT_GE(tet, 0) << "libtet is not loaded";
  ASSERT_GE(gmsh, 0) << "libgmsh is not loaded";
  EXPECT_LT(tet, gmsh) << "libgmsh is loaded before libtet: TetGen would bind to Gmsh's copy";
}

TEST(GmshTetgen, BothRunInOneProcess) {
  model::Model box = model::makeBox(Vec3(0, 0, 0), Vec3(1, 2, 3));
  for (int round = 0; round < 3; ++round) {
    driver::PipelineOptions opt;
    opt.surface.size = 0.4 - 0.1 * round;
    driver::PipelineResult r = driver::runPipeline(box, opt);
    EXPECT_GT(r.mesh.count(mesh::Topo::Tet), 0);
    EXPECT_TRUE(mesh::verify(r.mesh).ok()) << mesh::verify(r.mesh).summary();
  }
}
